// Shared helpers of the divecore._core bindings: numpy broadcasting, loops without the GIL.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <divecore/divecore.hpp>

#include <string>
#include <utility>
#include <vector>

namespace divecore_bindings {

namespace py = pybind11;
using namespace pybind11::literals;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Arguments broadcast against each other, as contiguous float64 arrays of one shape.
struct Broadcast {
  std::vector<Array> arrays;
  std::vector<py::ssize_t> shape;
  py::ssize_t size = 1;

  const double* data(std::size_t k) const { return arrays[k].data(); }

  /// An output array of the broadcast shape followed by `trailing`.
  Array output(std::vector<py::ssize_t> trailing = {}) const {
    std::vector<py::ssize_t> full = shape;
    full.insert(full.end(), trailing.begin(), trailing.end());
    return Array(full);
  }
};

inline Broadcast broadcast(const std::vector<py::object>& args) {
  py::module_ np = py::module_::import("numpy");
  py::list converted;
  for (const auto& a : args) {
    // Numbers or arrays of numbers only: None, text and other objects are a TypeError (numpy would
    // turn None into NaN and parse strings).
    const auto wrong = [&] {
      return py::type_error("expected a number or an array of numbers, got " +
                            std::string(py::str(py::type::of(a).attr("__name__"))));
    };
    if (a.is_none() || py::isinstance<py::str>(a) || py::isinstance<py::bytes>(a)) throw wrong();
    try {
      converted.append(np.attr("asarray")(a, "dtype"_a = "float64"));
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_ValueError) || e.matches(PyExc_TypeError)) throw wrong();
      throw;
    }
  }
  py::tuple together = np.attr("broadcast_arrays")(*converted);
  Broadcast b;
  for (auto item : together) b.arrays.push_back(Array::ensure(item));
  const Array& first = b.arrays.front();
  b.shape.assign(first.shape(), first.shape() + first.ndim());
  b.size = first.size();
  return b;
}

/// A 0-d result becomes a numpy float64 scalar, like scipy.special's functions.
inline py::object scalar_or_array(const Array& a) {
  if (a.ndim() == 0) return py::module_::import("numpy").attr("float64")(*a.data());
  return a;
}

/// Evaluate f(i) -> T for each element with the GIL released.
template <class F>
void each(py::ssize_t n, F&& f) {
  py::gil_scoped_release release;
  for (py::ssize_t i = 0; i < n; ++i) f(i);
}

template <class F, std::size_t... K>
py::object elementwise(F f, const Broadcast& b, std::index_sequence<K...>) {
  Array out = b.output();
  double* o = out.mutable_data();
  each(b.size, [&](py::ssize_t i) { o[i] = f(b.data(K)[i]...); });
  return scalar_or_array(out);
}

/// f applied elementwise over broadcast arguments: a numpy float64 array of their shape (a numpy
/// scalar for scalars), the loop without the GIL.
template <class F, class... Args>
py::object elementwise(F f, const Args&... args) {
  return elementwise(f, broadcast({py::object(args)...}), std::index_sequence_for<Args...>{});
}

inline divecore::Shape shape_at(const Broadcast& b, std::size_t first, int dims, py::ssize_t i) {
  divecore::Shape s(dims);
  for (int k = 0; k < dims; ++k) s[k] = b.data(first + k)[i];
  return s;
}

inline std::vector<py::object> as_objects(const py::args& args) {
  std::vector<py::object> v;
  for (auto a : args) v.push_back(py::reinterpret_borrow<py::object>(a));
  return v;
}

inline void require_arity(const divecore::Body& body, std::size_t got, std::size_t per_coordinate, const char* fn) {
  const std::size_t want = per_coordinate * body.shape_dimension();
  if (got != want) {
    throw py::type_error(std::string(fn) + "() takes " + std::to_string(want) + " array arguments for a body with " +
                         std::to_string(body.shape_dimension()) + " shape coordinates, got " + std::to_string(got));
  }
}

inline const char* region_name(divecore::Region r) {
  switch (r) {
    case divecore::Region::twisting: return "twisting";
    case divecore::Region::wobbling: return "wobbling";
    case divecore::Region::separatrix: return "separatrix";
  }
  return "";
}


void bind_dynamics(py::module_& m);
void bind_scan(py::module_& m);

}  // namespace divecore_bindings
