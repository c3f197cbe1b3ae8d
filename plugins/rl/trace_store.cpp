// The lazy trace store (see trace_store.hpp for the representation).
#include "mdp/rl/trace_store.hpp"

#include <algorithm>
#include <cmath>

#include "mdp/error.hpp"
#include "row_kernels.hpp"

namespace mdp::rl {
namespace {

// One bit per weight: the feature is in the live list (dutch traces only).
inline bool test_live(const std::uint64_t* live, std::uint32_t i) noexcept { return (live[i >> 6] >> (i & 63)) & 1; }
inline void clear_live(std::uint64_t* live, std::uint32_t i) noexcept {
  live[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
}

// Rows and sums are recomputed exactly at least this often, bounding the running sums' drift.
constexpr unsigned exact_every = 256;

}  // namespace

TraceStore::TraceStore(TileCoder coder, double init, std::uint64_t max_visits, bool dutch)
    : coder_(std::move(coder)),
      stride_((coder_.actions() + 7) / 8 * 8),
      dutch_(dutch),
      u_(coder_.size(), init),
      b_(coder_.size(), 0.0),
      live_(dutch ? (coder_.size() + 63) / 64 : 0, 0),
      // Live traces are distinct features, at most tilings per visit; one spare slot, since visits
      // store every feature at the list's end and count only new ones.
      touched_(static_cast<std::size_t>(std::min<std::uint64_t>(coder_.size(), max_visits * coder_.tilings())) + 1),
      cached_sp_(coder_.tilings()),
      cu_(coder_.tilings() * stride_, 0.0),
      cb_(coder_.tilings() * stride_, 0.0),
      su_(stride_, 0.0),
      sb_(stride_, 0.0) {
  for (const auto& g : coder_.groups()) {
    scale_.insert(scale_.end(), g.tilings, g.alpha_scale);
    scaled_ = scaled_ || g.alpha_scale != 1.0;
  }
  if (coder_.actions() > 65535) throw Error("tile-coded learners: at most 65535 actions");
  const std::size_t A = coder_.actions();
  // Grouped by the other action, so its running sums take one add per group.
  for (std::size_t a = 0; a < A; ++a) {
    share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
    for (std::size_t c = 0; c < A; ++c) {
      if (c == a) continue;
      for (std::size_t t = 0; t < coder_.tilings(); ++t) {
        if (coder_.tiling_hashed(t)) continue;
        const std::uint64_t* off = coder_.action_offsets(t);
        if (off[c] == off[a])
          share_.push_back(Share{static_cast<std::uint32_t>(t * stride_ + a),
                                 static_cast<std::uint32_t>(t * stride_ + c), static_cast<std::uint32_t>(c),
                                 static_cast<std::uint32_t>(t)});
      }
    }
  }
  share_begin_.push_back(static_cast<std::uint32_t>(share_.size()));
  invalidate();
}

void TraceStore::set_weights(std::span<const double> w) {
  if (w.size() != u_.size()) throw Error("tile-coded learner: weight vector of the wrong size");
  std::copy(w.begin(), w.end(), u_.begin());
  invalidate();
}

void TraceStore::invalidate() noexcept {
  std::fill(cached_sp_.begin(), cached_sp_.end(), ~std::uint64_t{0});
  sums_valid_ = false;
}

void TraceStore::begin_episode() noexcept {
  D_ = 0.0;
  p_ = 1.0;
}

double TraceStore::values(double* q) const noexcept {
  return detail::values_max(su_.data(), sb_.data(), D_, stride_, coder_.actions(), q);
}

// --- rows ---------------------------------------------------------------------------------------

void TraceStore::gather_all(const std::uint64_t* sp) noexcept {
  const std::size_t A = coder_.actions(), n = coder_.tilings(), S = stride_;
  for (std::size_t t = 0; t < n; ++t) {
    double* cu = cu_.data() + t * S;
    double* cb = cb_.data() + t * S;
    if (coder_.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto i = coder_.feature(t, sp[t], a);
        cu[a] = u_[i];
        cb[a] = b_[i];
      }
      continue;
    }
    cached_sp_[t] = sp[t];
    const double* ub = u_.data() + sp[t];
    const double* bb = b_.data() + sp[t];
    const std::uint64_t* off = coder_.action_offsets(t);
    for (std::size_t a = 0; a < A; ++a) {
      cu[a] = ub[off[a]];
      cb[a] = bb[off[a]];
    }
  }
  detail::block_sums(cu_.data(), cb_.data(), n, S, su_.data(), sb_.data());
  sums_valid_ = true;
  since_exact_ = 0;
}

long TraceStore::refresh(const std::uint64_t* sp) noexcept {
  const std::size_t A = coder_.actions(), n = coder_.tilings(), S = stride_;
  if (!sums_valid_) {
    gather_all(sp);
    long dense = 0;
    for (std::size_t t = 0; t < n; ++t) dense += !coder_.tiling_hashed(t);
    return dense;
  }
  long regathered = 0;
  const bool any_hashed = coder_.hashed();
  double* const su = su_.data();
  double* const sb = sb_.data();
  std::uint64_t* const csp = cached_sp_.data();
  for (std::size_t t = 0; t < n; ++t) {
    if (!any_hashed && csp[t] == sp[t]) continue;  // the common case: this tiling's row is current
    double* cu = cu_.data() + t * S;
    double* cb = cb_.data() + t * S;
    if (any_hashed && coder_.tiling_hashed(t)) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto i = coder_.feature(t, sp[t], a);
        const double nu = u_[i], nb = b_[i];
        su[a] += nu - cu[a];
        sb[a] += nb - cb[a];
        cu[a] = nu;
        cb[a] = nb;
      }
    } else if (csp[t] != sp[t]) {
      ++regathered;
      csp[t] = sp[t];
      detail::regather_row(u_.data() + sp[t], b_.data() + sp[t], coder_.action_offsets(t), A, cu, cb, su, sb);
    }
  }
  if (++since_exact_ >= exact_every) {
    detail::block_sums(cu_.data(), cb_.data(), n, S, su, sb);
    since_exact_ = 0;
  }
  return regathered;
}

// --- visits -------------------------------------------------------------------------------------

template <bool Read, bool Hashed, bool Dutch, bool Scaled>
double TraceStore::visit_impl(const Index* f, std::size_t a, double db, bool add) noexcept {
  // Locals, so the compiler need not reload members after each store.
  const double D = D_;
  const std::size_t S = stride_, n = coder_.tilings();
  double* const u = u_.data();
  double* const b = b_.data();
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  std::uint64_t* const live = live_.data();
  Index* const touched = touched_.data();
  const double* const sc = scale_.data();
  std::size_t nt = n_touched_;
  double su = 0.0, sb = 0.0;
  double dsu = 0.0, dsb = 0.0;  // changes of a's own running sums, added once at the end
  // Sequential read-modify-write: a hashed cell listed twice in f gets both updates (dense tilings
  // never share a cell, and their current values are the cached copies).
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = f[t];
    const bool cached = !Hashed || !coder_.tiling_hashed(t);
    const std::size_t k = t * S + a;
    const double bi = cached ? cb[k] : b[i];
    const double ui = cached ? cu[k] : u[i];
    if constexpr (Read) {
      su += ui;
      sb += bi;
    }
    const double w = ui + bi * D;
    const double dbt = Scaled ? db * sc[t] : db;
    const double nb = add ? bi + dbt : dbt;
    const double nu = w - nb * D;
    // A new trace joins the list, branch-free (whether it is new is unpredictable); dutch traces
    // consult the flags, since their b can return to exactly 0 while live.
    const bool fresh = Dutch ? (bi == 0.0) & (nb != 0.0) & !test_live(live, i) : (bi == 0.0) & (nb != 0.0);
    if constexpr (Dutch) live[i >> 6] |= std::uint64_t{fresh} << (i & 63);
    touched[nt] = i;
    nt += fresh;
    u[i] = nu;
    b[i] = nb;
    if (cached) {
      cu[k] = nu;
      cb[k] = nb;
      dsu += nu - ui;
      dsb += nb - bi;
    }
  }
  su_[a] += dsu;
  sb_[a] += dsb;
  copy_to_sharers(a);
  n_touched_ = nt;
  return su + D * sb;
}

void TraceStore::copy_to_sharers(std::size_t a) noexcept {
  // Other actions' copies of a's cells; one running-sum update per other action, not a chain of
  // read-modify-writes through memory.
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  const Share* const sh = share_.data();
  for (std::uint32_t j = share_begin_[a], e = share_begin_[a + 1]; j < e;) {
    const std::uint32_t c = sh[j].action;
    double gu = 0.0, gb = 0.0;
    do {
      const double nu = cu[sh[j].src], nb = cb[sh[j].src];
      gu += nu - cu[sh[j].dst];
      gb += nb - cb[sh[j].dst];
      cu[sh[j].dst] = nu;
      cb[sh[j].dst] = nb;
    } while (++j < e && sh[j].action == c);
    su_[c] += gu;
    sb_[c] += gb;
  }
}

double TraceStore::read(const Index* f, std::size_t a, double& b_sum) const noexcept {
  // Dense tilings' cells are read from the current rows, hashed ones from the weight arrays.
  double su = 0.0, sb = 0.0;
  for (std::size_t t = 0; t < coder_.tilings(); ++t) {
    if (!coder_.tiling_hashed(t)) {
      su += cu_[t * stride_ + a];
      sb += cb_[t * stride_ + a];
    } else {
      su += u_[f[t]];
      sb += b_[f[t]];
    }
  }
  b_sum = sb;
  return su + D_ * sb;
}

void TraceStore::visit(const Index* f, std::size_t a, double db, bool add) noexcept {
  if (coder_.hashed())
    dutch_ ? (void)visit_scaled<false, true, true>(f, a, db, add)
           : (void)visit_scaled<false, true, false>(f, a, db, add);
  else
    dutch_ ? (void)visit_scaled<false, false, true>(f, a, db, add)
           : (void)visit_scaled<false, false, false>(f, a, db, add);
}

double TraceStore::read_visit(const Index* f, std::size_t a, double db, bool add) noexcept {
  // Hashed tilings may share a cell within f: then read everything before writing anything.
  if (coder_.hashed()) {
    double sb;
    const double q = read(f, a, sb);
    visit(f, a, db, add);
    return q;
  }
  return dutch_ ? visit_scaled<true, false, true>(f, a, db, add) : visit_scaled<true, false, false>(f, a, db, add);
}

// --- true-online corrections --------------------------------------------------------------------

void TraceStore::shift(const Shift& s) noexcept {
  if (coder_.hashed())
    scaled_ ? shift_impl<true, true>(s.f, s.sp, s.action, s.du) : shift_impl<true, false>(s.f, s.sp, s.action, s.du);
  else
    scaled_ ? shift_impl<false, true>(s.f, s.sp, s.action, s.du) : shift_impl<false, false>(s.f, s.sp, s.action, s.du);
}

template <bool Hashed, bool Scaled>
void TraceStore::shift_impl(const Index* f, const std::uint64_t* sp, std::size_t a, double du) noexcept {
  // The rows may already be those of the next state: only cells in a current row have copies.
  const std::size_t S = stride_, n = coder_.tilings();
  double* const u = u_.data();
  double* const cu = cu_.data();
  const std::uint64_t* const csp = cached_sp_.data();
  double dsu = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = f[t];
    const double nu = u[i] - (Scaled ? du * scale_[t] : du);
    u[i] = nu;
    if ((!Hashed || !coder_.tiling_hashed(t)) && csp[t] == sp[t]) {
      const std::size_t k = t * S + a;
      dsu += nu - cu[k];
      cu[k] = nu;
    }
  }
  su_[a] += dsu;
  const Share* const sh = share_.data();
  for (std::uint32_t j = share_begin_[a], e = share_begin_[a + 1]; j < e;) {
    const std::uint32_t c = sh[j].action;
    double gu = 0.0;
    do {
      if (csp[sh[j].tiling] != sp[sh[j].tiling]) continue;
      const double nu = cu[sh[j].src];
      gu += nu - cu[sh[j].dst];
      cu[sh[j].dst] = nu;
    } while (++j < e && sh[j].action == c);
    su_[c] += gu;
  }
}

double TraceStore::shift_visit(const Shift& s, const Index* f, std::size_t a, double db) noexcept {
  return scaled_ ? shift_visit_impl<true>(s, f, a, db) : shift_visit_impl<false>(s, f, a, db);
}

template <bool Scaled>
double TraceStore::shift_visit_impl(const Shift& s, const Index* f, std::size_t a, double db) noexcept {
  // The rows are S's; the correction's features are those of the previous step (S_prev, A_prev). In
  // a tiling where both hit the same cell (the common case: same row, same action or one sharing its
  // cell) the correction and the visit read and write the cell once; elsewhere it is shift()'s.
  const double D = D_, du = s.du;
  const std::size_t S = stride_, n = coder_.tilings(), ap = s.action;
  const Index* const fp = s.f;
  const std::uint64_t* const spp = s.sp;
  const std::uint64_t* const csp = cached_sp_.data();
  double* const u = u_.data();
  double* const b = b_.data();
  double* const cu = cu_.data();
  double* const cb = cb_.data();
  std::uint64_t* const live = live_.data();
  Index* const touched = touched_.data();
  std::size_t nt = n_touched_;
  double su = 0.0, sb = 0.0, dsu = 0.0, dsb = 0.0, dsp = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = fp[t], j = f[t];
    const std::size_t k = t * S + a;
    const double old_u = cu[k], bi = cb[k];
    const double dut = Scaled ? du * scale_[t] : du, dbt = Scaled ? db * scale_[t] : db;
    double ui = old_u;
    if (i == j) {
      ui -= dut;  // u_j - du (the copy equals u_j); A_prev's copy, if another action, is a's sharer
    } else {
      const double nu = u[i] - dut;
      u[i] = nu;
      if (csp[t] == spp[t]) {  // the previous cell is in the current row (as A_prev's copy)
        const std::size_t kp = t * S + ap;
        dsp += nu - cu[kp];
        cu[kp] = nu;
      }
    }
    su += ui;
    sb += bi;
    const double w = ui + bi * D;
    const double nb = bi + dbt;
    const double nu = w - nb * D;
    const bool fresh = (bi == 0.0) & (nb != 0.0) & !test_live(live, j);  // as visit_impl
    live[j >> 6] |= std::uint64_t{fresh} << (j & 63);
    touched[nt] = j;
    nt += fresh;
    u[j] = nu;
    b[j] = nb;
    cu[k] = nu;
    cb[k] = nb;
    dsu += nu - old_u;
    dsb += nb - bi;
  }
  su_[ap] += dsp;
  su_[a] += dsu;
  sb_[a] += dsb;
  const Share* const sh = share_.data();
  // Copies of the corrected cells that are not also visited ones (those are a's below). With the
  // same action there are none: in a tiling whose row is unchanged the cell is the visited one.
  for (std::uint32_t q = share_begin_[ap], e = ap == a ? q : share_begin_[ap + 1]; q < e;) {
    const std::uint32_t c = sh[q].action;
    double gu = 0.0;
    do {
      const std::uint32_t t = sh[q].tiling;
      if (csp[t] != spp[t] || fp[t] == f[t]) continue;
      const double nu = cu[sh[q].src];
      gu += nu - cu[sh[q].dst];
      cu[sh[q].dst] = nu;
    } while (++q < e && sh[q].action == c);
    su_[c] += gu;
  }
  copy_to_sharers(a);
  n_touched_ = nt;
  return su + D * sb;
}

// --- rebase, cut, fold --------------------------------------------------------------------------

void TraceStore::rebase() noexcept {
  const double p = p_, D = D_;
  std::size_t keep = 0;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] *= p;
    if (b_[i] != 0.0)
      touched_[keep++] = i;
    else if (dutch_)
      clear_live(live_.data(), i);
  }
  n_touched_ = keep;
  // The same operations on the cached copies (cells without a trace have b = 0 and do not change),
  // then fresh exact sums (which also discards the running sums' drift).
  detail::rebase_rows(cu_.data(), cb_.data(), cu_.size(), D, p);
  if (sums_valid_) {
    detail::block_sums(cu_.data(), cb_.data(), coder_.tilings(), stride_, su_.data(), sb_.data());
    since_exact_ = 0;
  }
  D_ = 0.0;
  p_ = 1.0;
}

bool TraceStore::fold_traces(double bound, double& bad) noexcept {
  const double D = D_;
  bool ok = true;
  for (std::size_t k = 0; k < n_touched_; ++k) {
    const auto i = touched_[k];
    u_[i] += b_[i] * D;
    b_[i] = 0.0;
    if (dutch_) clear_live(live_.data(), i);
    if (ok && !(std::fabs(u_[i]) <= bound)) {
      ok = false;
      bad = u_[i];
    }
  }
  n_touched_ = 0;
  return ok;
}

bool TraceStore::cut(double bound, double& bad) noexcept {
  const double D = D_;
  const bool ok = fold_traces(bound, bad);
  detail::cut_rows(cu_.data(), cb_.data(), cu_.size(), D);
  // Each action's value su + D sb becomes its u sum (the same bits), with no b part.
  for (std::size_t a = 0; a < stride_; ++a) {
    su_[a] += D * sb_[a];
    sb_[a] = 0.0;
  }
  D_ = 0.0;
  p_ = 1.0;
  return ok;
}

bool TraceStore::fold(double bound, double& bad) noexcept {
  const bool ok = fold_traces(bound, bad);
  D_ = 0.0;
  p_ = 1.0;
  invalidate();  // the next episode gathers its rows and sums afresh
  return ok;
}

}  // namespace mdp::rl
