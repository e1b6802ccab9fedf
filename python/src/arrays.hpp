#pragma once
// numpy arrays across the binding: results handed over without a copy,
// inputs checked for dtype and shape with errors that name what is wrong.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "daf/audio/wav.hpp"

namespace daf::python {

namespace py = pybind11;

// A vector moved into a numpy array: the array owns it, nothing is copied.
template <class T>
py::array_t<T> owning_array(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(values));
  py::capsule owner(held, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), held->data(), owner);
}

// A numpy view of memory that `base` keeps alive (a message's field, say).
template <class T>
py::array_t<T> view_array(T* data, std::vector<py::ssize_t> shape, py::handle base) {
  return py::array_t<T>(std::move(shape), data, base);
}

// The numpy dtype name of T, for error messages.
template <class T>
std::string dtype_name() {
  return py::str(py::dtype::of<T>()).cast<std::string>();
}

// `what` as a C-contiguous array of T, refusing another dtype instead of
// converting it silently (a float64 clip is a mistake worth naming).
template <class T>
py::array_t<T, py::array::c_style> checked_array(const py::array& a, const std::string& what) {
  if (!py::isinstance<py::array_t<T>>(a))
    throw py::type_error(what + " must be a numpy array of " + dtype_name<T>() + ", got " +
                         py::str(a.dtype()).cast<std::string>() + " (convert it with .astype(numpy." + dtype_name<T>() + "))");
  return py::array_t<T, py::array::c_style>::ensure(a);
}

// C++ errors of bad input (E...: ConfigError, ClipError, ...) become Python's
// ValueError with the same message; everything else stays a RuntimeError.
template <class E, class... Rest>
void rethrow_as_value_error(const std::exception_ptr& p) {
  try {
    std::rethrow_exception(p);
  } catch (const E& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (...) {
    if constexpr (sizeof...(Rest) > 0) rethrow_as_value_error<Rest...>(std::current_exception());
    else throw;  // the next translator's, or pybind11's RuntimeError
  }
}
template <class... E>
void errors_as_value_error() {
  py::register_local_exception_translator([](std::exception_ptr p) {
    if (p) rethrow_as_value_error<std::invalid_argument, E...>(p);
  });
}

// A binaural clip: float32 frames x 2, left then right, at `sample_rate`.
audio::Audio clip_from_array(const py::array& samples, int sample_rate);

}  // namespace daf::python
