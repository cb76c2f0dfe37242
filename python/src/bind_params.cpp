// SPDX-License-Identifier: BSD-3-Clause
// fingersmc.Params: the C++ Params<double> with its field names, each field
// a writable numpy view of the C++ storage.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "fingersmc/params.hpp"
#include "validation.hpp"

namespace fingersmc::py {

namespace {

using P = Params<double>;

/// One field of Params: its name, its member and its doc with the unit.
struct VectorField {
  const char* name;
  JointVector<double> P::*member;
  const char* doc;
};

// In the order of the C++ struct; gravity_mps2 (two values) is apart.
const VectorField kFields[] = {
    {"mass_kg", &P::mass_kg, "M_i: link masses [kg], shape (3,). Default (0.0090, 0.0032, 0.0010)."},
    {"inertia_kgm2", &P::inertia_kgm2,
     "I_i: inertia about the link's centre of mass, out of plane [kg m^2], shape (3,)."},
    {"length_m", &P::length_m, "L_i: link lengths [m], shape (3,). Default (0.038, 0.021, 0.016)."},
    {"com_m", &P::com_m, "a, b, c: centre of mass of link i from its proximal joint, on the link axis [m]."},
    {"attach_m", &P::attach_m, "a_i: tendon attachment on link i, from joint i, along the link [m]."},
    {"diameter_m", &P::diameter_m,
     "t_i: link diameter at the attachment [m]; the flexor attaches at +t_i/2 (palm side), the "
     "extensor at -t_i/2."},
    {"tendon_angle_rad", &P::tendon_angle_rad,
     "beta_i: angle between tendon and link [rad]. Default 10 deg each."},
    {"viscous_Nms", &P::viscous_Nms, "b_i: viscous friction on the relative joint rate [N m s]."},
};
constexpr const char* kGravityDoc =
    "g: gravity in the base frame [m/s^2], shape (2,); x along the metacarpal, y to the palm side. "
    "Default (0, -9.81).";

template <int N>
NDArray<double> view(Eigen::Matrix<double, N, 1>& v, nb::handle owner) {
  const std::size_t shape[1] = {static_cast<std::size_t>(N)};
  return NDArray<double>{nb::cast(nb::ndarray<nb::numpy, double>(v.data(), 1, shape, owner))};
}

void setField(P& p, const std::string& name, nb::handle value) {
  for (const VectorField& f : kFields) {
    if (name == f.name) {
      p.*f.member = toFixedVector<double, kJoints>(value, name, false);
      return;
    }
  }
  if (name == "gravity_mps2") {
    p.gravity_mps2 = toFixedVector<double, 2>(value, name, false);
    return;
  }
  throw nb::type_error(("Params: unexpected keyword argument '" + name + "'").c_str());
}

std::vector<std::string> fieldNames() {
  std::vector<std::string> names;
  for (const VectorField& f : kFields) names.emplace_back(f.name);
  names.emplace_back("gravity_mps2");
  return names;
}

nb::dict state(nb::handle self) {
  nb::dict d;
  for (const std::string& name : fieldNames()) d[name.c_str()] = self.attr(name.c_str()).attr("tolist")();
  return d;
}

std::string repr(nb::handle self) {
  std::string s = "Params(";
  bool first = true;
  for (const std::string& name : fieldNames()) {
    s += (first ? "" : ", ") + name + "=" +
         nb::cast<std::string>(nb::repr(self.attr(name.c_str()).attr("tolist")()));
    first = false;
  }
  return s + ")";
}

}  // namespace

void bindParams(nb::module_& m) {
  nb::class_<P> cls(
      m, "Params",
      "The finger's physical parameters in SI units, paper Table 1 as defaults (C++ "
      "fingersmc::Params<double>). Index 0 is link/joint 1 (proximal, MCP), 1 the middle link "
      "(PIP), 2 the distal link (DIP). Each field is a writable numpy view: p.mass_kg[0] = 0.01 "
      "changes the parameters. Params(**fields) sets fields by name.");
  cls.def(
      "__init__",
      [](P* self, nb::kwargs kwargs) {
        new (self) P();
        for (auto [key, value] : kwargs) setField(*self, nb::cast<std::string>(key), value);
      },
      "Table 1 defaults, with the fields given by name replaced (array-likes of 3 values; 2 for "
      "gravity_mps2).");
  for (const VectorField& f : kFields) {
    const auto member = f.member;
    const std::string name = f.name;
    cls.def_prop_rw(
        f.name, [member](nb::handle self) { return view<kJoints>(nb::cast<P&>(self).*member, self); },
        [member, name](P& p, ArrayLike v) { p.*member = toFixedVector<double, kJoints>(v, name, false); },
        f.doc);
  }
  cls.def_prop_rw(
      "gravity_mps2", [](nb::handle self) { return view<2>(nb::cast<P&>(self).gravity_mps2, self); },
      [](P& p, ArrayLike v) { p.gravity_mps2 = toFixedVector<double, 2>(v, "gravity_mps2", false); },
      kGravityDoc);
  cls.def(
      "validate", [](const P& p) { raiseIfInvalid(validate(p), ""); },
      "Checks every field as the C++ validate(Params) does; raises ValueError naming each bad field and "
      "index, e.g. \"mass_kg[0]: must be positive (got -1)\".");
  cls.def(
      "is_valid", [](const P& p) { return validate(p).ok(); }, "True when validate() would not raise.");
  cls.def_static("field_names", &fieldNames, "The names of the fields, in the order of the C++ struct.");
  cls.def(
      "tendon_lever_arm_m",
      [](const P& p, int i) {
        if (i < 0 || i >= kJoints) throw nb::index_error("link must be 0, 1 or 2");
        return tendonLeverArm(p, i);
      },
      "link"_a, "Lever arm of tendon `link` about its own joint [m]: a_i sin(beta_i) + t_i/2 cos(beta_i).");
  cls.def(
      "copy", [](const P& p) { return P(p); }, "A copy that does not share storage.");
  cls.def("__copy__", [](const P& p) { return P(p); });
  cls.def(
      "__deepcopy__", [](const P& p, nb::handle) { return P(p); }, "memo"_a);
  cls.def("__getstate__", &state);
  cls.def("__setstate__", [](P& p, const nb::dict& d) {
    new (&p) P();
    for (auto [key, value] : d) setField(p, nb::cast<std::string>(key), value);
  });
  cls.def("__eq__", [](const P& a, const P& b) {
    bool eq = a.gravity_mps2 == b.gravity_mps2;
    for (const VectorField& f : kFields) eq = eq && (a.*f.member == b.*f.member);
    return eq;
  });
  cls.def("__repr__", &repr);
}

}  // namespace fingersmc::py
