// SPDX-License-Identifier: BSD-3-Clause
// fingersmc.Model (float64) and fingersmc.ModelF32 (float32): the core's
// dynamics, kinematics and tendon statics as methods, on a (3,) state or
// an (N, 3) batch of states.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <limits>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "fingersmc/dynamics.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/tendons.hpp"
#include "validation.hpp"

namespace fingersmc::py {

namespace {

constexpr const char* kBatchNote =
    " Arrays in, arrays out: (3,) vectors, or (N, 3) batches of rows (every array argument with the same "
    "N), computed in C++ over the rows without the GIL.";

template <class S>
using Vec = JointVector<S>;

int checkLink(int link) {
  if (link < 0 || link >= kJoints)
    throw nb::index_error("link must be 0 (proximal), 1 (middle) or 2 (distal)");
  return link;
}

template <class S>
void bindDynamics(nb::class_<Model<S>>& cls) {
  using M = Model<S>;
  cls.def(
      "mass_matrix",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {3, 3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(massMatrix(m, RelativeTrig<S>(x[0])), out);
        });
      },
      "theta"_a,
      (std::string(
           "Mass matrix M(theta) [kg m^2], (3, 3) or (N, 3, 3), symmetric positive definite; theta the "
           "joint angles [rad] (paper eq. 1, docs/model.md).") +
       kBatchNote)
          .c_str());
  cls.def(
      "coriolis_vector",
      [](const M& m, ArrayLike theta, ArrayLike omega) {
        return mapRows<S, 2>({theta, omega}, {"theta", "omega"}, {3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(coriolisVector(m, RelativeTrig<S>(x[0]), x[1]), out);
        });
      },
      "theta"_a, "omega"_a,
      (std::string("The paper's C(theta, omega) [N m]: Coriolis, centrifugal and viscous friction torques; "
                   "theta [rad], omega the joint rates [rad/s].") +
       kBatchNote)
          .c_str());
  cls.def(
      "coriolis_centrifugal",
      [](const M& m, ArrayLike theta, ArrayLike omega) {
        return mapRows<S, 2>({theta, omega}, {"theta", "omega"}, {3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(coriolisCentrifugal(m, RelativeTrig<S>(x[0]), x[1]), out);
        });
      },
      "theta"_a, "omega"_a,
      (std::string("Coriolis and centrifugal torques without friction [N m]; theta [rad], omega [rad/s].") +
       kBatchNote)
          .c_str());
  cls.def(
      "coriolis_matrix",
      [](const M& m, ArrayLike theta, ArrayLike omega) {
        return mapRows<S, 2>({theta, omega}, {"theta", "omega"}, {3, 3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(coriolisMatrix(m, RelativeTrig<S>(x[0]), x[1]), out);
        });
      },
      "theta"_a, "omega"_a,
      (std::string("Coriolis matrix N(theta, omega) [kg m^2/s] from the Christoffel symbols: N omega is "
                   "coriolis_centrifugal() and dM/dt - 2N is skew-symmetric.") +
       kBatchNote)
          .c_str());
  cls.def(
      "gravity_vector",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(gravityVector(m, Trig<S>(x[0])), out);
        });
      },
      "theta"_a,
      (std::string("Gravity torques G(theta) = dV/dtheta [N m] for the model's gravity_mps2; theta [rad].") +
       kBatchNote)
          .c_str());
}

template <class S>
void bindDynamicsWithTorque(nb::class_<Model<S>>& cls) {
  using M = Model<S>;
  cls.def(
      "forward_dynamics",
      [](const M& m, ArrayLike theta, ArrayLike omega, ArrayLike u, ArrayLike tau_d) {
        if (tau_d.h.is_none()) {
          return mapRows<S, 3>(
              {theta, omega, u}, {"theta", "omega", "u"}, {3},
              [&m](const Vec<S>* x, S* out) { storeRowMajor(forwardDynamics(m, x[0], x[1], x[2]), out); });
        }
        return mapRows<S, 4>({theta, omega, u, tau_d}, {"theta", "omega", "u", "tau_d"}, {3},
                             [&m](const Vec<S>* x, S* out) {
                               storeRowMajor(forwardDynamics(m, x[0], x[1], x[2], x[3]), out);
                             });
      },
      "theta"_a, "omega"_a, "u"_a, nb::arg("tau_d").none() = nb::none(),
      (std::string("Joint accelerations M^-1 (u + tau_d - C - G) [rad/s^2] (paper eq. 1); theta [rad], omega "
                   "[rad/s], u the joint torques [N m], tau_d a disturbance torque [N m] (default 0).") +
       kBatchNote)
          .c_str());
  cls.def(
      "inverse_dynamics",
      [](const M& m, ArrayLike theta, ArrayLike omega, ArrayLike alpha, ArrayLike tau_d) {
        if (tau_d.h.is_none()) {
          return mapRows<S, 3>(
              {theta, omega, alpha}, {"theta", "omega", "alpha"}, {3},
              [&m](const Vec<S>* x, S* out) { storeRowMajor(inverseDynamics(m, x[0], x[1], x[2]), out); });
        }
        return mapRows<S, 4>({theta, omega, alpha, tau_d}, {"theta", "omega", "alpha", "tau_d"}, {3},
                             [&m](const Vec<S>* x, S* out) {
                               storeRowMajor(inverseDynamics(m, x[0], x[1], x[2], x[3]), out);
                             });
      },
      "theta"_a, "omega"_a, "alpha"_a, nb::arg("tau_d").none() = nb::none(),
      (std::string(
           "Joint torques u = M alpha + C + G - tau_d [N m] (paper eq. 1); theta [rad], omega [rad/s], "
           "alpha the joint accelerations [rad/s^2], tau_d [N m] (default 0).") +
       kBatchNote)
          .c_str());
  cls.def(
      "kinetic_energy",
      [](const M& m, ArrayLike theta, ArrayLike omega) {
        return mapRowsAny<S, 2>({theta, omega}, {"theta", "omega"}, {},
                                [&m](const Vec<S>* x, S* out) { *out = kineticEnergy(m, x[0], x[1]); });
      },
      "theta"_a, "omega"_a,
      "Kinetic energy 1/2 omega^T M omega [J]: a float, or shape (N,) for a batch; theta [rad], omega "
      "[rad/s].");
  cls.def(
      "potential_energy",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {},
                             [&m](const Vec<S>* x, S* out) { *out = potentialEnergy(m, x[0]); });
      },
      "theta"_a,
      "Potential energy -sum_i M_i g . p_ci [J], zero at the MCP: a float, or shape (N,) for a batch; theta "
      "[rad].");
}

/// A point of a link: (2,) or (N, 2); its Jacobian: (2, 3) or (N, 2, 3).
template <class S, class Point, class Jacobian>
void bindPoint(nb::class_<Model<S>>& cls, const char* name, const char* jac_name, Point point, Jacobian jac,
               const std::string& what) {
  using M = Model<S>;
  cls.def(
      name,
      [point](const M& m, ArrayLike theta, int link) {
        checkLink(link);
        return mapRows<S, 1>({theta}, {"theta"}, {2}, [&](const Vec<S>* x, S* out) {
          storeRowMajor(point(m, Trig<S>(x[0]), link), out);
        });
      },
      "theta"_a, "link"_a,
      ("Position of " + what + " of link `link` (0..2) in the base frame [m], (2,) or (N, 2); theta [rad].")
          .c_str());
  cls.def(
      jac_name,
      [jac](const M& m, ArrayLike theta, int link) {
        checkLink(link);
        return mapRows<S, 1>({theta}, {"theta"}, {2, 3}, [&](const Vec<S>* x, S* out) {
          storeRowMajor(jac(m, Trig<S>(x[0]), link), out);
        });
      },
      "theta"_a, "link"_a,
      ("d(position of " + what + ")/d(theta) [m/rad], (2, 3) or (N, 2, 3); theta [rad].").c_str());
}

template <class S>
void bindKinematics(nb::class_<Model<S>>& cls) {
  using M = Model<S>;
  cls.def(
      "joint_positions",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {4, 2}, [&m](const Vec<S>* x, S* out) {
          const FingerPoints<S> p = jointPositions(m, Trig<S>(x[0]));
          for (const Vector2<S>* v : {&p.mcp, &p.pip, &p.dip, &p.tip}) {
            storeRowMajor(*v, out);
            out += 2;
          }
        });
      },
      "theta"_a,
      (std::string(
           "Positions [m] of the MCP (the origin), PIP, DIP joints and the fingertip, rows of (x, y): "
           "(4, 2) or (N, 4, 2); theta [rad].") +
       kBatchNote)
          .c_str());
  cls.def(
      "fingertip_position",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {2}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(fingertipPosition(m, Trig<S>(x[0])), out);
        });
      },
      "theta"_a, "Fingertip position (x, y) in the base frame [m], (2,) or (N, 2); theta [rad].");
  cls.def(
      "fingertip_jacobian",
      [](const M& m, ArrayLike theta) {
        return mapRows<S, 1>({theta}, {"theta"}, {2, 3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(fingertipJacobian(m, Trig<S>(x[0])), out);
        });
      },
      "theta"_a, "d(fingertip position)/d(theta) [m/rad], (2, 3) or (N, 2, 3); theta [rad].");
  bindPoint<S>(
      cls, "centre_of_mass", "centre_of_mass_jacobian",
      [](const M& m, const Trig<S>& t, int l) { return centreOfMass(m, t, l); },
      [](const M& m, const Trig<S>& t, int l) { return centreOfMassJacobian(m, t, l); },
      "the centre of mass");
  bindPoint<S>(
      cls, "flexor_attachment", "flexor_attachment_jacobian",
      [](const M& m, const Trig<S>& t, int l) { return flexorAttachment(m, t, l); },
      [](const M& m, const Trig<S>& t, int l) { return flexorAttachmentJacobian(m, t, l); },
      "the flexor attachment (a_i along the link, +t_i/2 to the palm side)");
  bindPoint<S>(
      cls, "extensor_attachment", "extensor_attachment_jacobian",
      [](const M& m, const Trig<S>& t, int l) { return extensorAttachment(m, t, l); },
      [](const M& m, const Trig<S>& t, int l) { return extensorAttachmentJacobian(m, t, l); },
      "the extensor attachment (a_i along the link, -t_i/2)");
}

template <class S>
nb::object allocate(const Model<S>& m, ArrayLike theta, ArrayLike u, const AllocationOptions<S>& o) {
  raiseIfInvalid(validate(o), "");
  const Rows<S> th = toRows<S>(theta, "theta");
  const Rows<S> uu = toRows<S>(u, "u");
  if (th.batch != uu.batch || th.n != uu.n) throw nb::value_error("u: must have the shape of theta");
  std::unique_ptr<S[]> flexor(new S[th.n * kJoints]), extensor(new S[th.n * kJoints]);
  std::vector<Status> status(th.n);
  {
    nb::gil_scoped_release release;
    for (std::size_t i = 0; i < th.n; ++i) {
      TendonForces<S> f;
      const Vec<S> x = loadVector(th.data + i * kJoints);
      status[i] =
          allocateTendonForces(tendonMap(m, RelativeTrig<S>(x)), loadVector(uu.data + i * kJoints), o, f);
      storeRowMajor(f.flexor, flexor.get() + i * kJoints);
      storeRowMajor(f.extensor, extensor.get() + i * kJoints);
    }
  }
  std::vector<std::size_t> shape = th.batch ? std::vector<std::size_t>{th.n, 3} : std::vector<std::size_t>{3};
  nb::object statuses;
  if (th.batch) {
    nb::list l;
    for (Status s : status) l.append(toString(s));
    statuses = l;
  } else {
    statuses = nb::str(toString(status[0]));
  }
  return nb::make_tuple(ownArray<S>(std::move(flexor), shape), ownArray<S>(std::move(extensor), shape),
                        statuses);
}

template <class S>
void bindTendons(nb::class_<Model<S>>& cls) {
  using M = Model<S>;
  cls.def(
      "tendon_map",
      [](const M& m, ArrayLike theta) {
        nb::object both = mapRowsAny<S, 1>({theta}, {"theta"}, {2, 3, 3}, [&m](const Vec<S>* x, S* out) {
          const TendonMap<S> R = tendonMap(m, RelativeTrig<S>(x[0]));
          storeRowMajor(R.flexor, out);
          storeRowMajor(R.extensor, out + 9);
        });
        auto part = [&both](int k) {
          return both.attr("__getitem__")(nb::make_tuple(nb::ellipsis(), k,
                                                         nb::slice(nb::none(), nb::none(), nb::none()),
                                                         nb::slice(nb::none(), nb::none(), nb::none())));
        };
        return nb::make_tuple(part(0), part(1));
      },
      "theta"_a,
      (std::string("The tendon map R(theta) [m] as (flexor, extensor), each (3, 3) or (N, 3, 3), upper "
                   "triangular: u = flexor @ F + extensor @ F' (paper eq. 2); theta [rad].") +
       kBatchNote)
          .c_str());
  cls.def(
      "tendon_torques",
      [](const M& m, ArrayLike theta, ArrayLike flexor_N, ArrayLike extensor_N) {
        return mapRows<S, 3>({theta, flexor_N, extensor_N}, {"theta", "flexor_N", "extensor_N"}, {3},
                             [&m](const Vec<S>* x, S* out) {
                               TendonForces<S> f;
                               f.flexor = x[1];
                               f.extensor = x[2];
                               storeRowMajor(tendonMap(m, RelativeTrig<S>(x[0])).jointTorques(f), out);
                             });
      },
      "theta"_a, "flexor_N"_a, "extensor_N"_a,
      (std::string(
           "Joint torques [N m] that the tendon forces flexor_N, extensor_N [N] apply: R(theta) F; theta "
           "[rad].") +
       kBatchNote)
          .c_str());
  cls.def(
      "allocate_tendon_forces",
      [](const M& m, ArrayLike theta, ArrayLike u, double pretension_N, ArrayLike max_flexor_N,
         ArrayLike max_extensor_N) {
        AllocationOptions<S> o;
        o.pretension_N = static_cast<S>(pretension_N);
        if (!max_flexor_N.h.is_none())
          o.max_flexor_N = toFixedVector<S, kJoints>(max_flexor_N, "max_flexor_N", true);
        if (!max_extensor_N.h.is_none())
          o.max_extensor_N = toFixedVector<S, kJoints>(max_extensor_N, "max_extensor_N", true);
        return allocate(m, theta, u, o);
      },
      "theta"_a, "u"_a, "pretension_N"_a = 0.0, "max_flexor_N"_a = nb::none(),
      "max_extensor_N"_a = nb::none(),
      "Pull-only tendon forces for the joint torques u [N m] at theta [rad] (C++ allocateTendonForces): "
      "returns "
      "(flexor [N], extensor [N], status), status one of 'ok', 'clipped', 'singular', 'non_finite' (a list "
      "of "
      "them for an (N, 3) batch). pretension_N [N] is the least force on every tendon, max_flexor_N and "
      "max_extensor_N [N] the per-tendon limits (one value or three; default no limit). Bad options raise "
      "ValueError naming the field.");
}

template <class S>
void bindAppendixB(nb::class_<Model<S>>& cls) {
  using M = Model<S>;
  cls.def(
      "flexor_forces_appendix_b",
      [](const M& m, ArrayLike theta, ArrayLike u) {
        return mapRows<S, 2>({theta, u}, {"theta", "u"}, {3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(flexorForcesAppendixB(m.params(), x[0], x[1]), out);
        });
      },
      "theta"_a, "u"_a,
      "Flexor forces F_1..F_3 [N] for the torques u [N m] at theta [rad], the paper's Appendix B closed "
      "forms "
      "as printed (signs free: a negative force means the extensor should pull). (3,) or (N, 3).");
  cls.def(
      "extensor_forces_appendix_b",
      [](const M& m, ArrayLike theta, ArrayLike u) {
        return mapRows<S, 2>({theta, u}, {"theta", "u"}, {3}, [&m](const Vec<S>* x, S* out) {
          storeRowMajor(extensorForcesAppendixB(m.params(), x[0], x[1]), out);
        });
      },
      "theta"_a, "u"_a,
      "Extensor forces F'_1..F'_3 [N] for the torques u [N m] at theta [rad], Appendix B as printed (signs "
      "free). (3,) or (N, 3).");
}

template <class S>
void bindModelType(nb::module_& m, const char* name, const char* doc) {
  using M = Model<S>;
  nb::class_<M> cls(m, name, doc);
  cls.def(
      "__init__",
      [](M* self, const Params<double>* params) {
        const Params<double> p = params ? *params : Params<double>{};
        raiseIfInvalid(validate(p), "");
        new (self) M(p.template cast<S>());
      },
      "params"_a = nb::none(),
      "The model of `params` (a Params; default Table 1). Raises ValueError naming the field when the "
      "parameters do not validate.");
  cls.def_prop_ro(
      "params", [](const M& mm) { return mm.params().template cast<double>(); },
      "A copy of the parameters (as float64; a float32 model holds them rounded to float32).");
  cls.def_prop_ro(
      "dtype", [](const M&) { return dtypeName<S>(); },
      "The scalar type of the arrays it takes and returns.");
  bindDynamics<S>(cls);
  bindDynamicsWithTorque<S>(cls);
  bindKinematics<S>(cls);
  bindTendons<S>(cls);
  bindAppendixB<S>(cls);
}

}  // namespace

void bindModel(nb::module_& m) {
  bindModelType<double>(m, "Model",
                        "The finger model in float64 (C++ fingersmc::Model<double>): the parameters and the "
                        "constants derived from them, with the core's functions as methods. Inputs are "
                        "converted to float64.");
  bindModelType<float>(
      m, "ModelF32",
      "The finger model in float32 (C++ fingersmc::Model<float>, as firmware computes it): the "
      "parameters rounded to float32 (Params::cast<float>()), inputs converted to float32, "
      "float32 arrays out.");
}

}  // namespace fingersmc::py
