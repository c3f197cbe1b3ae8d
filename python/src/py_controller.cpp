#include "py_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <pybind11/numpy.h>

namespace py = pybind11;

namespace mdp::python {
namespace {

std::shared_ptr<py::object> hold(py::object o) {
  return std::shared_ptr<py::object>(new py::object(std::move(o)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

std::size_t checked(long long v, std::size_t n, const char* who) {
  if (v < 0 || static_cast<std::size_t>(v) >= n)
    throw py::value_error(fmt::format("{}: action {} is outside the action space Discrete({})", who, v, n));
  return static_cast<std::size_t>(v);
}

}  // namespace

std::size_t to_action(py::handle r, std::size_t n, const char* who) {
  if (PyBool_Check(r.ptr())) throw py::type_error(fmt::format("{}: an action is an integer, not a bool", who));
  if (PyFloat_Check(r.ptr())) {
    const double v = PyFloat_AsDouble(r.ptr());
    if (std::isnan(v)) throw py::value_error(fmt::format("{}: the action is NaN", who));
    throw py::type_error(fmt::format("{}: an action is an integer, not the float {}", who, v));
  }
  if (py::isinstance<py::array>(r)) {
    auto a = py::reinterpret_borrow<py::array>(r);
    if (a.size() != 1)
      throw py::value_error(fmt::format("{}: expected one action, got an array of {} values", who, a.size()));
    const char kind = a.dtype().kind();
    if (kind == 'f') {
      const double v = py::cast<double>(a.attr("item")());
      if (std::isnan(v)) throw py::value_error(fmt::format("{}: the action is NaN", who));
    }
    if (kind != 'i' && kind != 'u')
      throw py::type_error(
          fmt::format("{}: an action is an integer, not of dtype {}", who, py::str(a.dtype()).cast<std::string>()));
    return checked(py::cast<long long>(a.attr("item")()), n, who);
  }
  if (PyIndex_Check(r.ptr())) {
    py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(r.ptr()));
    if (!i) throw py::error_already_set();
    const long long v = PyLong_AsLongLong(i.ptr());
    if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
    return checked(v, n, who);
  }
  throw py::type_error(fmt::format("{}: an action is an integer, not {}", who,
                                   py::str(py::type::of(r).attr("__name__")).cast<std::string>()));
}

PyController::PyController(const Problem& p, py::object fn) : p_(&p), writer_(p), buf_(observation_size(p)) {
  if (py::hasattr(fn, "reset") && PyCallable_Check(fn.attr("reset").ptr())) reset_ = hold(fn.attr("reset"));
  fn_ = hold(std::move(fn));
}

PyController::PyController(const Problem& p, std::shared_ptr<py::object> fn, std::shared_ptr<py::object> reset)
    : p_(&p), writer_(p), buf_(observation_size(p)), fn_(std::move(fn)), reset_(std::move(reset)) {}

std::unique_ptr<Controller> PyController::clone() const {
  return std::unique_ptr<Controller>(new PyController(*p_, fn_, reset_));
}

std::size_t PyController::act(const Observation& o) {
  writer_.write(o, buf_);  // without the GIL: only this clone's buffers
  py::gil_scoped_acquire gil;
  py::array_t<double> obs(static_cast<py::ssize_t>(buf_.size()));
  std::copy(buf_.begin(), buf_.end(), obs.mutable_data());
  return to_action((*fn_)(obs), p_->actions().size(), "policy");
}

void PyController::reset() {
  if (!reset_) return;
  py::gil_scoped_acquire gil;
  (*reset_)();
}

}  // namespace mdp::python
