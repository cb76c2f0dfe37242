// SPDX-License-Identifier: BSD-3-Clause
// Arrays between numpy and the core's fixed-size Eigen types: a (3,)
// vector or an (N, 3) batch in, new C-ordered numpy arrays out. Batches
// run over their rows in C++ with the GIL released.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "fingersmc/types.hpp"

namespace fingersmc::py {

namespace nb = nanobind;

template <class S>
using InArray = nb::ndarray<const S, nb::c_contig, nb::device::cpu>;
template <class S>
using OutArray = nb::ndarray<nb::numpy, S>;

/// An argument that accepts any array-like (a numpy array of any dtype, a
/// list, a tuple, a number), converted by toArray(). It is an nb::handle
/// with another name in the signatures and stubs: numpy.typing.ArrayLike.
struct ArrayLike {
  nb::handle h;
  operator nb::handle() const { return h; }  // NOLINT: implicit by design
};

/// A returned numpy array of S; typed numpy.typing.NDArray[...] in the stubs.
template <class S>
struct NDArray {
  nb::object o;
};

/// The numpy dtype name of S, for messages.
template <class S>
constexpr const char* dtypeName() {
  return sizeof(S) == 4 ? "float32" : "float64";
}

/// Any array-like (numpy array of any dtype, list, tuple, scalar) as a
/// C-contiguous array of S: arrays of S pass without a copy.
template <class S>
InArray<S> toArray(nb::handle h, const char* name) {
  InArray<S> out;
  if (nb::try_cast(h, out, true)) return out;
  nb::object np = nb::module_::import_("numpy");
  nb::object converted;
  try {
    converted = np.attr("ascontiguousarray")(h, nb::arg("dtype") = dtypeName<S>());
  } catch (nb::python_error& e) {
    throw nb::value_error((std::string(name) + ": not an array of numbers: " + e.what()).c_str());
  }
  if (!nb::try_cast(converted, out, false))
    throw nb::value_error((std::string(name) + ": not an array of numbers").c_str());
  return out;
}

/// A shape as text, "(N, 3)".
inline std::string shapeText(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

/// Rows of an input: one vector of `width` values (batch false) or N of them.
template <class S>
struct Rows {
  InArray<S> array;
  const S* data = nullptr;
  std::size_t n = 1;
  bool batch = false;
};

template <class S>
Rows<S> toRows(nb::handle h, const char* name, std::size_t width = kJoints) {
  Rows<S> r;
  r.array = toArray<S>(h, name);
  const std::size_t nd = r.array.ndim();
  if (nd == 1 && r.array.shape(0) == width) {
    r.n = 1;
  } else if (nd == 2 && r.array.shape(1) == width) {
    r.n = r.array.shape(0);
    r.batch = true;
  } else {
    std::vector<std::size_t> shape;
    for (std::size_t i = 0; i < nd; ++i) shape.push_back(r.array.shape(i));
    throw nb::value_error((std::string(name) + ": expected shape (" + std::to_string(width) + ",) or (N, " +
                           std::to_string(width) + "), got " + shapeText(shape))
                              .c_str());
  }
  r.data = r.array.data();
  return r;
}

/// A new numpy array of the given shape that owns `data` (C order).
template <class S>
nb::object ownArray(std::unique_ptr<S[]> data, const std::vector<std::size_t>& shape) {
  S* raw = data.release();
  nb::capsule owner(raw, [](void* p) noexcept { delete[] static_cast<S*>(p); });
  return nb::cast(OutArray<S>(raw, shape.size(), shape.data(), owner));
}

/// Stores a fixed-size Eigen matrix in row-major order.
template <class Derived>
void storeRowMajor(const Eigen::MatrixBase<Derived>& m, typename Derived::Scalar* out) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) *out++ = m(r, c);
}

/// A JointVector from `width` values at p.
template <class S>
JointVector<S> loadVector(const S* p) {
  return JointVector<S>(p[0], p[1], p[2]);
}

/// One array of the given shape from a single input or an array with a
/// leading batch dimension: f(const JointVector<S>* inputs, S* out) fills
/// one row of `prod(tail)` values. Every input must be a (3,) vector or an
/// (N, 3) batch of the same N. An empty tail gives a float for a single input.
template <class S, std::size_t K, class F>
nb::object mapRowsAny(const std::array<nb::handle, K>& handles, const std::array<const char*, K>& names,
                      const std::vector<std::size_t>& tail, F f) {
  std::array<Rows<S>, K> in;
  for (std::size_t k = 0; k < K; ++k) in[k] = toRows<S>(handles[k], names[k]);
  for (std::size_t k = 1; k < K; ++k) {
    if (in[k].batch != in[0].batch || in[k].n != in[0].n)
      throw nb::value_error((std::string(names[k]) + ": must have the shape of " + names[0] +
                             " ((3,), or (N, 3) with the same N)")
                                .c_str());
  }
  std::size_t width = 1;
  for (std::size_t t : tail) width *= t;
  const std::size_t n = in[0].n;
  std::unique_ptr<S[]> out(new S[n * width]);
  {
    nb::gil_scoped_release release;
    std::array<JointVector<S>, K> row;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < K; ++k) row[k] = loadVector(in[k].data + i * kJoints);
      f(row.data(), out.get() + i * width);
    }
  }
  if (!in[0].batch && tail.empty()) return nb::float_(static_cast<double>(out[0]));
  std::vector<std::size_t> shape;
  if (in[0].batch) shape.push_back(n);
  shape.insert(shape.end(), tail.begin(), tail.end());
  return ownArray<S>(std::move(out), shape);
}

/// mapRowsAny() for a non-empty tail: always an array.
template <class S, std::size_t K, class F>
NDArray<S> mapRows(const std::array<nb::handle, K>& handles, const std::array<const char*, K>& names,
                   const std::vector<std::size_t>& tail, F f) {
  return NDArray<S>{mapRowsAny<S, K>(handles, names, tail, f)};
}

/// A single fixed-size Eigen vector or matrix as a new numpy array.
template <class Derived>
nb::object toNumpy(const Eigen::MatrixBase<Derived>& m) {
  using S = typename Derived::Scalar;
  std::unique_ptr<S[]> out(new S[static_cast<std::size_t>(m.size())]);
  storeRowMajor(m, out.get());
  std::vector<std::size_t> shape;
  if (m.cols() == 1) {
    shape = {static_cast<std::size_t>(m.rows())};
  } else {
    shape = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  }
  return ownArray<S>(std::move(out), shape);
}

/// A vector of `size` values from an array-like (a scalar is broadcast when
/// `broadcast` is set), for option fields.
template <class S, int N>
Eigen::Matrix<S, N, 1> toFixedVector(nb::handle h, const std::string& name, bool broadcast) {
  InArray<S> a = toArray<S>(h, name.c_str());
  Eigen::Matrix<S, N, 1> v;
  if (broadcast && a.size() == 1) {  // numpy makes a scalar a (1,) array here
    v.setConstant(a.data()[0]);
  } else if (a.ndim() == 1 && a.shape(0) == static_cast<std::size_t>(N)) {
    for (int i = 0; i < N; ++i) v(i) = a.data()[i];
  } else {
    throw nb::value_error(
        (name + ": expected " + std::to_string(N) + " values" + (broadcast ? " or one for every joint" : ""))
            .c_str());
  }
  return v;
}

}  // namespace fingersmc::py

namespace nanobind::detail {

template <>
struct type_caster<fingersmc::py::ArrayLike> {
  NB_TYPE_CASTER(fingersmc::py::ArrayLike, const_name("numpy.typing.ArrayLike"))
  bool from_python(handle src, uint8_t, cleanup_list*) noexcept {
    value.h = src;
    return true;
  }
  static handle from_cpp(const fingersmc::py::ArrayLike& v, rv_policy, cleanup_list*) noexcept {
    return v.h.inc_ref();
  }
};

template <class S>
struct type_caster<fingersmc::py::NDArray<S>> {
  NB_TYPE_CASTER(fingersmc::py::NDArray<S>, const_name<sizeof(S) == 4>("numpy.typing.NDArray[numpy.float32]",
                                                                       "numpy.typing.NDArray[numpy.float64]"))
  bool from_python(handle, uint8_t, cleanup_list*) noexcept { return false; }
  static handle from_cpp(const fingersmc::py::NDArray<S>& v, rv_policy, cleanup_list*) noexcept {
    return v.o.inc_ref();
  }
};

}  // namespace nanobind::detail
