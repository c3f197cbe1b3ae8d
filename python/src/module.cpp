// libmdp_ext: the pybind11 extension behind the Python package libmdp (python/libmdp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "batch.hpp"
#include "mdp/config.hpp"
#include "mdp/error.hpp"
#include "mdp/evaluate.hpp"
#include "mdp/io.hpp"
#include "mdp/plugins/all.hpp"
#include "mdp/runs/report.hpp"
#include "py_controller.hpp"

namespace py = pybind11;
using namespace mdp;
using mdp::python::Batch;

namespace {

/// A loaded, immutable problem (shared by every env made from it).
struct ProblemRef {
  std::shared_ptr<const Problem> p;
};

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;  // lives as long as the process: plugin code may sit in it
    register_all_plugins(*reg);
    return reg;
  }();
  return *r;
}

ProblemRef load(const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<Override> ov;
  for (const auto& s : overrides) ov.push_back(parse_override(s));
  auto p = Problem::load(file, registry(), std::move(ov));
  ConfigNode::check_overrides_used(p->config());
  return {std::move(p)};
}

template <class T>
py::array view(std::vector<T>& v, std::vector<py::ssize_t> shape, py::handle base, py::dtype dt) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
  for (std::size_t d = shape.size(); d-- > 1;) strides[d - 1] = strides[d] * shape[d];
  return py::array(dt, shape, strides, v.data(), base);
}

py::dict buffers(py::object self) {
  auto& b = self.cast<Batch&>();
  const auto n = static_cast<py::ssize_t>(b.size());
  const auto& p = b.problem();
  const auto sd = static_cast<py::ssize_t>(python::observation_size(p));
  const auto nt = static_cast<py::ssize_t>(p.term_names().size());
  const auto nm = static_cast<py::ssize_t>(p.metrics().size());
  const auto f64 = py::dtype::of<double>(), i64 = py::dtype::of<std::int64_t>(), u1 = py::dtype("bool");
  py::dict d;
  d["obs"] = view(b.obs, {n, sd}, self, f64);
  d["reward"] = view(b.reward, {n}, self, f64);
  d["terms"] = view(b.terms, {nt, n}, self, f64);  // one row per term
  d["signals"] = view(b.signals, {nm, n}, self, f64);
  d["terminated"] = view(b.terminated, {n}, self, u1);
  d["truncated"] = view(b.truncated, {n}, self, u1);
  d["absorbed"] = view(b.absorbed, {n}, self, u1);
  d["pending_reset"] = view(b.pending_reset, {n}, self, u1);
  d["actions"] = view(b.actions, {n}, self, i64);
  d["scenario"] = view(b.scenario, {n}, self, i64);
  d["next_scenario"] = view(b.next_scenario, {n}, self, i64);
  d["steps"] = view(b.steps, {n}, self, i64);
  return d;
}

/// Checks a batch of actions (shape, dtype, NaN) and copies them into the batch's buffer.
void take_actions(Batch& b, const py::array& a) {
  const auto n = static_cast<py::ssize_t>(b.size());
  if (a.ndim() != 1 || a.shape(0) != n) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += fmt::format("{}{}", d ? ", " : "", a.shape(d));
    throw py::value_error(fmt::format("actions: expected shape ({},), got ({})", n, shape));
  }
  const char kind = a.dtype().kind();
  if (kind == 'f') {
    auto f = py::array_t<double, py::array::forcecast>::ensure(a);
    for (py::ssize_t i = 0; i < n; ++i)
      if (std::isnan(f.at(i))) throw py::value_error(fmt::format("actions[{}] is NaN", i));
  }
  if (kind != 'i' && kind != 'u')
    throw py::type_error(
        fmt::format("actions: expected integers, got dtype {}", py::str(a.dtype()).cast<std::string>()));
  auto c = py::array_t<std::int64_t, py::array::forcecast | py::array::c_style>::ensure(a);
  std::copy_n(c.data(), n, b.actions.data());
}

py::tuple get_state(Batch& b, std::size_t i) {
  const auto& e = b.episode(i);
  const auto& r = e.rng.state();
  return py::make_tuple(e.x, e.prev, e.action, e.info, e.reward_info, e.terms, e.reward, e.last_action, e.t, e.absorbed,
                        e.terminated, std::vector<std::uint64_t>(r.begin(), r.end()), b.scenario[i],
                        b.pending_reset[i] != 0, b.truncated[i] != 0, b.terminated[i] != 0, e.draws, e.signals,
                        e.step_signals);
}

void set_state(Batch& b, std::size_t i, const py::tuple& s) {
  auto& e = b.episode(i);
  auto put = [](std::vector<double>& dst, const py::handle& h) {
    const auto v = h.cast<std::vector<double>>();
    if (v.size() != dst.size()) throw py::value_error("episode state of another problem");
    dst = v;
  };
  put(e.x, s[0]), put(e.prev, s[1]), put(e.action, s[2]), put(e.info, s[3]), put(e.reward_info, s[4]);
  put(e.terms, s[5]);
  e.reward = s[6].cast<double>(), e.last_action = s[7].cast<std::size_t>(), e.t = s[8].cast<int>();
  e.absorbed = s[9].cast<bool>(), e.terminated = s[10].cast<bool>();
  const auto r = s[11].cast<std::vector<std::uint64_t>>();
  e.rng.set_state({r.at(0), r.at(1), r.at(2), r.at(3)});
  b.scenario[i] = s[12].cast<std::int64_t>();
  if (s.size() >= 19) put(e.draws, s[16]), put(e.signals, s[17]), put(e.step_signals, s[18]);
  b.refresh(i);
  b.pending_reset[i] = s[13].cast<bool>(), b.truncated[i] = s[14].cast<bool>(), b.terminated[i] = s[15].cast<bool>();
}

/// Scores each (name, callable) with mdp::evaluate; returns mdp evaluate's JSON and CSV text.
py::tuple evaluate_py(const ProblemRef& pr, const std::vector<std::pair<std::string, py::object>>& policies,
                      const std::string& set, int threads) {
  const auto& p = *pr.p;
  if (set != "test" && set != "train")
    throw py::value_error(fmt::format("scenarios '{}': expected 'test' or 'train'", set));
  const auto& scen = set == "test" ? p.test_scenarios() : p.train_scenarios();
  std::vector<EvalSummary> rows;
  std::vector<double> seconds;
  for (const auto& [name, fn] : policies) {
    python::PyController c(p, fn);
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    rows.push_back(mdp::evaluate(p, c, name, scen, threads));
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  auto j = runs::report_json(p, rows, set);
  j["space_hash"] = fmt::format("{:016x}", p.space_hash());
  j["resolved_crc32"] = crc32(p.resolved_yaml());
  for (std::size_t r = 0; r < rows.size(); ++r) j["controllers"][r]["evaluate_seconds"] = seconds[r];
  return py::make_tuple(j.dump(2), runs::report_csv(p, rows));
}

void bind_problem(py::module_& m) {
  py::class_<ProblemRef>(m, "Problem")
      .def_property_readonly("name", [](const ProblemRef& r) { return r.p->name(); })
      .def_property_readonly("source_file", [](const ProblemRef& r) { return r.p->source_file().string(); })
      .def_property_readonly("horizon", [](const ProblemRef& r) { return r.p->horizon(); })
      .def_property_readonly("dt", [](const ProblemRef& r) { return r.p->dt(); })
      .def_property_readonly("discount", [](const ProblemRef& r) { return r.p->discount(); })
      .def_property_readonly("state",
                             [](const ProblemRef& r) {
                               std::vector<py::tuple> out;
                               for (const auto& d : r.p->state_space().dims())
                                 out.push_back(py::make_tuple(d.name, d.min, d.max, d.unit));
                               return out;
                             })
      .def_property_readonly("actions",
                             [](const ProblemRef& r) {
                               std::vector<py::tuple> out;
                               for (const auto& d : r.p->actions().dims())
                                 out.push_back(py::make_tuple(d.name, d.values, d.unit));
                               return out;
                             })
      .def_property_readonly("signals",
                             [](const ProblemRef& r) {
                               std::vector<py::tuple> out;
                               const auto& s = r.p->signals();
                               for (std::size_t k = 0; k < s.size(); ++k)
                                 out.push_back(py::make_tuple(s.names()[k], s.min(k), s.max(k)));
                               return out;
                             })
      .def_property_readonly("observation",
                             [](const ProblemRef& r) {
                               // (name, min, max): the declared observation, or the state and the signals
                               const auto lo = python::observation_low(*r.p), hi = python::observation_high(*r.p);
                               const auto names = python::observation_names(*r.p);
                               std::vector<py::tuple> out;
                               for (std::size_t k = 0; k < lo.size(); ++k)
                                 out.push_back(py::make_tuple(names[k], lo[k], hi[k]));
                               return out;
                             })
      .def_property_readonly("sensor_names", [](const ProblemRef& r) { return r.p->sensor_names(); })
      .def_property_readonly("observation_declared", [](const ProblemRef& r) { return r.p->observation().declared; })
      .def_property_readonly("action_count", [](const ProblemRef& r) { return r.p->actions().size(); })
      .def("action_values",
           [](const ProblemRef& r, std::size_t a) {
             if (a >= r.p->actions().size()) throw py::value_error(fmt::format("no action {}", a));
             const auto v = r.p->actions().values(a);
             return std::vector<double>(v.begin(), v.end());
           })
      .def_property_readonly("term_names", [](const ProblemRef& r) { return r.p->term_names(); })
      .def_property_readonly("metrics",
                             [](const ProblemRef& r) {
                               std::vector<py::tuple> out;
                               for (const auto& mt : r.p->metrics()) out.push_back(py::make_tuple(mt.name, mt.unit));
                               return out;
                             })
      .def_property_readonly("figure_names", [](const ProblemRef& r) { return figure_names(*r.p); })
      .def("scenarios",
           [](const ProblemRef& r, const std::string& set) {
             if (set != "test" && set != "train") throw py::value_error("scenario set: 'test' or 'train'");
             return set == "test" ? r.p->test_scenarios() : r.p->train_scenarios();
           })
      .def("scenarios_crc32", [](const ProblemRef& r, const std::string& s) { return runs::scenarios_crc32(*r.p, s); })
      .def_property_readonly("has_out_of_bounds", [](const ProblemRef& r) { return r.p->has_out_of_bounds(); })
      .def_property_readonly("out_of_bounds_penalty", [](const ProblemRef& r) { return r.p->out_of_bounds_penalty(); })
      .def_property_readonly("space_hash",
                             [](const ProblemRef& r) { return fmt::format("{:016x}", r.p->space_hash()); })
      .def_property_readonly("resolved_yaml", [](const ProblemRef& r) { return r.p->resolved_yaml(); });
}

void bind_batch(py::module_& m) {
  py::class_<Batch>(m, "Batch")
      .def(py::init([](const ProblemRef& r, std::size_t n, int threads, const std::string& set, const std::string& ab) {
             if (ab != "terminate" && ab != "horizon")
               throw py::value_error(fmt::format("absorbing '{}': expected 'terminate' or 'horizon'", ab));
             const auto mode = ab == "terminate" ? python::Absorbing::terminate : python::Absorbing::horizon;
             return std::make_unique<Batch>(r.p, n, threads, set, mode);
           }),
           py::arg("problem"), py::arg("num_envs"), py::arg("threads"), py::arg("scenarios"), py::arg("absorbing"))
      .def_property_readonly("threads", &Batch::threads)
      .def("buffers", &buffers)
      .def("reset",
           [](Batch& b, const py::array_t<bool, py::array::c_style | py::array::forcecast>& mask) {
             if (mask.size() != static_cast<py::ssize_t>(b.size())) throw py::value_error("reset mask: wrong size");
             b.reset({reinterpret_cast<const std::uint8_t*>(mask.data()), b.size()});
           })
      .def("step",
           [](Batch& b, const py::array& a) {
             take_actions(b, a);
             py::gil_scoped_release nogil;
             b.step();
           })
      .def("step_into",
           [](Batch& b, const py::array& a, py::array_t<double, py::array::c_style>& f,
              py::array_t<bool, py::array::c_style>& u) {
             // f, u: fresh arrays of out_doubles() and out_bytes() the step writes its outputs into
             if (static_cast<std::size_t>(f.size()) != b.out_doubles() ||
                 static_cast<std::size_t>(u.size()) != b.out_bytes())
               throw py::value_error("step_into: output arrays of the wrong size");
             take_actions(b, a);
             const Batch::Out out{f.mutable_data(), reinterpret_cast<std::uint8_t*>(u.mutable_data())};
             py::gil_scoped_release nogil;
             b.step(out);
           })
      .def_property_readonly("out_sizes", [](const Batch& b) { return py::make_tuple(b.out_doubles(), b.out_bytes()); })
      .def("step_one", &Batch::step_one)
      .def("set_infos", &Batch::set_infos)
      .def("get_state", &get_state)
      .def("set_state", &set_state);
}

}  // namespace

PYBIND11_MODULE(libmdp_ext, m) {
  m.doc() = "libmdp's C++ core: problems, batched episodes and the evaluator";
  auto error = py::register_exception<mdp::Error>(m, "Error", PyExc_RuntimeError);
  py::register_exception<mdp::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<mdp::NumericError>(m, "NumericError", error.ptr());
  bind_problem(m);
  bind_batch(m);
  m.def("load", &load, py::arg("file"), py::arg("overrides") = std::vector<std::string>{});
  m.def("evaluate", &evaluate_py, py::arg("problem"), py::arg("policies"), py::arg("scenarios") = "test",
        py::arg("threads") = 1);
  m.def("aggregate", [](const std::vector<double>& v) {
    const auto a = aggregate(v);
    return py::make_tuple(a.mean, a.ci95, a.stddev);
  });
  m.def("to_action", [](py::handle a, std::size_t n) { return python::to_action(a, n, "action"); });
}
