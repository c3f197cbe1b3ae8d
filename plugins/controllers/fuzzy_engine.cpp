#include "mdp/controllers/fuzzy_engine.hpp"

#include <algorithm>
#include <cmath>

#include <fl/Headers.h>
#include <fmt/format.h>

#include "mdp/error.hpp"

namespace mdp::controllers {
namespace {

constexpr double tol = 1e-6;

bool near(double a, double b) { return std::fabs(a - b) <= tol * std::max(1.0, std::fabs(a) + std::fabs(b)); }

template <class T>
T* term_as(const std::string& file, fl::Variable& v, const std::string& term, const char* type) {
  if (!v.hasTerm(term)) throw Error(fmt::format("{}: variable '{}' has no term '{}'", file, v.getName(), term));
  auto* t = dynamic_cast<T*>(v.getTerm(term));
  if (!t)
    throw Error(fmt::format("{}: term '{}' of '{}' must be a {} (it is a {}), the shape the fuzzy controller tunes",
                            file, term, v.getName(), type, v.getTerm(term)->className()));
  return t;
}

FuzzyShape::Input read_input(const std::string& file, fl::InputVariable& v) {
  auto* cold = term_as<fl::Ramp>(file, v, "cold", "Ramp");
  auto* neutral = term_as<fl::Trapezoid>(file, v, "neutral", "Trapezoid");
  auto* hot = term_as<fl::Ramp>(file, v, "hot", "Ramp");
  const double a = neutral->getVertexA(), b = neutral->getVertexB(), c = neutral->getVertexC(),
               d = neutral->getVertexD();
  FuzzyShape::Input s{(b + c) / 2, (c - b) / 2, b - a};
  if (!(a < b && b <= c && c < d) || !near(d - c, b - a) || !near(cold->getStart(), b) || !near(cold->getEnd(), a) ||
      !near(hot->getStart(), c) || !near(hot->getEnd(), d))
    throw Error(fmt::format(
        "{}: '{}' must be cold Ramp({} {}), neutral Trapezoid({} {} {} {}), hot Ramp({} {}) with equal ramps (a "
        "symmetric "
        "partition around the neutral set), got cold Ramp({} {}), hot Ramp({} {})",
        file, v.getName(), b, a, a, b, c, d, c, d, cold->getStart(), cold->getEnd(), hot->getStart(), hot->getEnd()));
  return s;
}

FuzzyShape::Output read_output(const std::string& file, fl::OutputVariable& v) {
  auto* low = term_as<fl::Trapezoid>(file, v, "low", "Trapezoid");
  auto* medium = term_as<fl::Triangle>(file, v, "medium", "Triangle");
  auto* high = term_as<fl::Trapezoid>(file, v, "high", "Trapezoid");
  const double lo = medium->getVertexA(), mid = medium->getVertexB(), hi = medium->getVertexC();
  const double mn = v.getMinimum(), mx = v.getMaximum();
  if (!(mn <= lo && lo <= mid && mid <= hi && hi <= mx) || !near(low->getVertexA(), mn) ||
      !near(low->getVertexB(), mn) || !near(low->getVertexC(), lo) || !near(low->getVertexD(), mid) ||
      !near(high->getVertexA(), mid) || !near(high->getVertexB(), hi) || !near(high->getVertexC(), mx) ||
      !near(high->getVertexD(), mx))
    throw Error(fmt::format(
        "{}: '{}' must be low Trapezoid({} {} {} {}), medium Triangle({} {} {}), high Trapezoid({} {} {} {}) "
        "within its range [{}, {}] (a partition the fuzzy controller tunes)",
        file, v.getName(), mn, mn, lo, mid, lo, mid, hi, mid, hi, mx, mx, mn, mx));
  return {lo, mid, hi};
}

void write_input(fl::InputVariable& v, const FuzzyShape::Input& s) {
  const double c = s.centre, h = std::max(0.0, s.halfwidth), r = std::max(1e-6, s.ramp);
  auto* cold = static_cast<fl::Ramp*>(v.getTerm("cold"));
  auto* neutral = static_cast<fl::Trapezoid*>(v.getTerm("neutral"));
  auto* hot = static_cast<fl::Ramp*>(v.getTerm("hot"));
  cold->setStart(c - h);
  cold->setEnd(c - h - r);
  neutral->setVertexA(c - h - r);
  neutral->setVertexB(c - h);
  neutral->setVertexC(c + h);
  neutral->setVertexD(c + h + r);
  hot->setStart(c + h);
  hot->setEnd(c + h + r);
}

FuzzyShape::Output write_output(fl::OutputVariable& v, FuzzyShape::Output s) {
  const double mn = v.getMinimum(), mx = v.getMaximum();
  s.low = std::clamp(s.low, mn, mx);
  s.medium = std::clamp(s.medium, s.low, mx);
  s.high = std::clamp(s.high, s.medium, mx);
  auto* low = static_cast<fl::Trapezoid*>(v.getTerm("low"));
  auto* medium = static_cast<fl::Triangle*>(v.getTerm("medium"));
  auto* high = static_cast<fl::Trapezoid*>(v.getTerm("high"));
  low->setVertexC(s.low);
  low->setVertexD(s.medium);
  medium->setVertexA(s.low);
  medium->setVertexB(s.medium);
  medium->setVertexC(s.high);
  high->setVertexA(s.medium);
  high->setVertexB(s.high);
  return s;
}

}  // namespace

std::array<double, FuzzyShape::count> FuzzyShape::to_array() const {
  return {sensor.centre, sensor.halfwidth, sensor.ramp, mass.centre, mass.halfwidth, mass.ramp,
          vent.low,      vent.medium,      vent.high,   fan.low,     fan.medium,     fan.high};
}

FuzzyShape FuzzyShape::from_array(const std::array<double, count>& v) {
  FuzzyShape s;
  s.sensor = {v[0], v[1], v[2]};
  s.mass = {v[3], v[4], v[5]};
  s.vent = {v[6], v[7], v[8]};
  s.fan = {v[9], v[10], v[11]};
  return s;
}

FuzzyEngine::FuzzyEngine(const std::filesystem::path& fll, FuzzyNames names)
    : names_(std::move(names)), file_(fll.string()) {
  try {
    fl::FllImporter importer;
    engine_.reset(importer.fromFile(file_));
  } catch (const fl::Exception& e) {
    throw Error(fmt::format("{}: not a valid FLL engine: {}", file_, e.getWhat()));
  }
  bind();
  shape_.sensor = read_input(file_, *in_s_);
  shape_.mass = read_input(file_, *in_m_);
  shape_.vent = read_output(file_, *out_v_);
  shape_.fan = read_output(file_, *out_f_);
  vent_range_ = {out_v_->getMinimum(), out_v_->getMaximum()};
  fan_range_ = {out_f_->getMinimum(), out_f_->getMaximum()};
  std::string status;
  if (!engine_->isReady(&status)) throw Error(fmt::format("{}: the fuzzy engine is not ready:\n{}", file_, status));
}

FuzzyEngine::FuzzyEngine(const FuzzyEngine& o)
    : engine_(o.engine_->clone()),
      names_(o.names_),
      file_(o.file_),
      shape_(o.shape_),
      vent_range_(o.vent_range_),
      fan_range_(o.fan_range_) {
  bind();
}

FuzzyEngine& FuzzyEngine::operator=(const FuzzyEngine& o) {
  if (this != &o) {
    FuzzyEngine copy(o);
    std::swap(engine_, copy.engine_);
    names_ = copy.names_;
    file_ = copy.file_;
    shape_ = copy.shape_;
    vent_range_ = copy.vent_range_;
    fan_range_ = copy.fan_range_;
    bind();
  }
  return *this;
}

FuzzyEngine::~FuzzyEngine() = default;

void FuzzyEngine::bind() {
  auto& e = *engine_;
  auto input = [&](const std::string& n, const char* role) {
    if (!e.hasInputVariable(n)) throw Error(fmt::format("{}: no input variable '{}' ({})", file_, n, role));
    return e.getInputVariable(n);
  };
  auto output = [&](const std::string& n, const char* role) {
    if (!e.hasOutputVariable(n)) throw Error(fmt::format("{}: no output variable '{}' ({})", file_, n, role));
    return e.getOutputVariable(n);
  };
  in_s_ = input(names_.sensor, "the sensor temperature");
  in_m_ = input(names_.mass, "the interior-mass temperature");
  out_v_ = output(names_.vent, "the vent temperature");
  out_f_ = output(names_.fan, "the fan flow");
}

void FuzzyEngine::set_shape(const FuzzyShape& s) {
  write_input(*in_s_, s.sensor);
  write_input(*in_m_, s.mass);
  shape_.sensor = s.sensor;
  shape_.mass = s.mass;
  shape_.vent = write_output(*out_v_, s.vent);
  shape_.fan = write_output(*out_f_, s.fan);
}

void FuzzyEngine::process(double sensor, double mass, double& vent, double& fan) {
  in_s_->setValue(sensor);
  in_m_->setValue(mass);
  engine_->process();
  vent = out_v_->getValue();
  fan = out_f_->getValue();
}

bool FuzzyEngine::ready(std::string* status) const { return engine_->isReady(status); }

}  // namespace mdp::controllers
