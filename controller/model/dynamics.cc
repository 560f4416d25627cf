#include <s4c/controller/model/dynamics.h>

#include <cmath>

namespace s4c {
namespace {

// Parent-to-body placement of body k at joint position q: R_PB = R_PJ Rz(q) for a revolute
// joint; p_PB = p_PJ + R_PJ e_z q for a prismatic one.
inline void Placement(const Body& b, double q, Eigen::Matrix3d* R, Eigen::Vector3d* p) noexcept {
  if (b.type == JointType::kRevolute) {
    const double c = std::cos(q), s = std::sin(q);
    R->col(0) = c * b.R_PJ.col(0) + s * b.R_PJ.col(1);
    R->col(1) = -s * b.R_PJ.col(0) + c * b.R_PJ.col(1);
    R->col(2) = b.R_PJ.col(2);
    *p = b.p_PJ;
  } else {
    *R = b.R_PJ;
    *p = b.p_PJ + q * b.R_PJ.col(2);
  }
}

inline bool SizesOk(const RobotModel& model, const DynamicsWorkspace& ws,
                    const JointVector& v) noexcept {
  return v.size() == model.dof() && ws.dof() == model.dof();
}

}  // namespace

Status ForwardKinematics(const RobotModel& model, DynamicsWorkspace& ws,
                         const JointVector& q) noexcept {
  if (!SizesOk(model, ws, q)) return Status::kBadSize;
  if (!q.allFinite()) return Status::kNotFinite;
  const auto& bodies = model.bodies();
  for (int k = 0; k < model.dof(); ++k) {
    Placement(bodies[k], q(k), &ws.R_PB[k], &ws.p_PB[k]);
    if (k == 0) {
      ws.R_WB[0] = ws.R_PB[0];
      ws.p_WB[0] = ws.p_PB[0];
    } else {
      ws.p_WB[k] = ws.p_WB[k - 1] + ws.R_WB[k - 1] * ws.p_PB[k];
      ws.R_WB[k] = ws.R_WB[k - 1] * ws.R_PB[k];
    }
  }
  return Status::kOk;
}

Eigen::Isometry3d LinkPose(const RobotModel& model, const DynamicsWorkspace& ws, int link) noexcept {
  const LinkInfo& l = model.links()[link];
  if (l.body < 0) return l.X_BL;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = ws.R_WB[l.body];
  X_WB.translation() = ws.p_WB[l.body];
  return X_WB * l.X_BL;
}

Status PointJacobian(const RobotModel& model, const DynamicsWorkspace& ws, int link,
                     const Eigen::Vector3d& p_L, Jacobian* J) noexcept {
  if (link < 0 || link >= static_cast<int>(model.links().size()) || ws.dof() != model.dof())
    return Status::kBadSize;
  if (!p_L.allFinite()) return Status::kNotFinite;
  const int n = model.dof();
  J->setZero(6, n);
  const LinkInfo& l = model.links()[link];
  if (l.body < 0) return Status::kOk;
  const Eigen::Vector3d p_W =
      ws.p_WB[l.body] + ws.R_WB[l.body] * (l.X_BL.linear() * p_L + l.X_BL.translation());
  const auto& bodies = model.bodies();
  for (int k = 0; k <= l.body; ++k) {
    const Eigen::Vector3d z = ws.R_WB[k].col(2);
    if (bodies[k].type == JointType::kRevolute) {
      J->col(k).head<3>() = z.cross(p_W - ws.p_WB[k]);
      J->col(k).tail<3>() = z;
    } else {
      J->col(k).head<3>() = z;
    }
  }
  return J->allFinite() ? Status::kOk : Status::kNotFinite;
}

namespace {

// `inertia(k)` gives body k's inertia (the model's own, or identified parameters);
// `drive(k)` the joint's torque beyond the rigid body (friction, offset, armature).
template <typename Inertia, typename Drive>
Status RneaWith(const RobotModel& model, const Inertia& inertia, const Drive& drive, DynamicsWorkspace& ws,
                const JointVector& q, const JointVector& dq, const JointVector& ddq,
                const Eigen::Vector3d& gravity, JointVector* tau) noexcept {
  if (!SizesOk(model, ws, q) || dq.size() != q.size() || ddq.size() != q.size())
    return Status::kBadSize;
  if (!q.allFinite() || !dq.allFinite() || !ddq.allFinite() || !gravity.allFinite())
    return Status::kNotFinite;
  const int n = model.dof();
  const auto& bodies = model.bodies();
  // Forward pass: velocities and accelerations of each body frame, in that frame. Gravity
  // enters as an upward acceleration of the base.
  Eigen::Vector3d w_p = Eigen::Vector3d::Zero(), dw_p = Eigen::Vector3d::Zero(), a_p = -gravity;
  for (int k = 0; k < n; ++k) {
    const Body& b = bodies[k];
    Eigen::Matrix3d& R = ws.R_PB[k];
    Eigen::Vector3d& p = ws.p_PB[k];
    Placement(b, q(k), &R, &p);
    const Eigen::Vector3d a_origin = a_p + dw_p.cross(p) + w_p.cross(w_p.cross(p));
    Eigen::Vector3d w = R.transpose() * w_p;
    Eigen::Vector3d dw = R.transpose() * dw_p;
    Eigen::Vector3d a = R.transpose() * a_origin;
    if (b.type == JointType::kRevolute) {
      // w_k = R^T w_p + dq e_z; dw_k = R^T dw_p + ddq e_z + (R^T w_p) x (dq e_z).
      dw += Eigen::Vector3d(w.y() * dq(k), -w.x() * dq(k), ddq(k));
      w.z() += dq(k);
    } else {
      // a_k = R^T a_origin + 2 w_k x (dq e_z) + ddq e_z.
      a += Eigen::Vector3d(2.0 * w.y() * dq(k), -2.0 * w.x() * dq(k), ddq(k));
    }
    const BodyInertia& I = inertia(k);
    ws.f[k] = I.mass * a + dw.cross(I.h) + w.cross(w.cross(I.h));
    ws.n[k] = I.I_O * dw + w.cross(I.I_O * w) + I.h.cross(a);
    ws.w[k] = w;
    ws.dw[k] = dw;
    ws.a[k] = a;
    w_p = w;
    dw_p = dw;
    a_p = a;
  }
  // Backward pass: accumulate forces towards the base and project on the joint axes.
  tau->resize(n);
  for (int k = n - 1; k >= 0; --k) {
    (*tau)(k) = (bodies[k].type == JointType::kRevolute ? ws.n[k].z() : ws.f[k].z()) + drive(k);
    if (k > 0) {
      const Eigen::Vector3d Rf = ws.R_PB[k] * ws.f[k];
      ws.f[k - 1] += Rf;
      ws.n[k - 1] += ws.R_PB[k] * ws.n[k] + ws.p_PB[k].cross(Rf);
    }
  }
  return tau->allFinite() ? Status::kOk : Status::kNotFinite;
}

template <typename Inertia>
Status MassMatrixWith(const RobotModel& model, const Inertia& inertia, DynamicsWorkspace& ws,
                      const JointVector& q, JointMatrix* M) noexcept {
  if (!SizesOk(model, ws, q)) return Status::kBadSize;
  if (!q.allFinite()) return Status::kNotFinite;
  const int n = model.dof();
  const auto& bodies = model.bodies();
  for (int k = 0; k < n; ++k) {
    Placement(bodies[k], q(k), &ws.R_PB[k], &ws.p_PB[k]);
    ws.Ic[k] = inertia(k);
  }
  // Composite inertias: each body plus everything beyond it, in its own frame.
  for (int k = n - 1; k > 0; --k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = ws.R_PB[k];
    X.translation() = ws.p_PB[k];
    ws.Ic[k - 1].Add(ws.Ic[k], X);
  }
  M->resize(n, n);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int k = 0; k < n; ++k) {
    const BodyInertia& Ic = ws.Ic[k];
    // Spatial force (n, f) = Ic S_k of a unit motion of joint k.
    Eigen::Vector3d nk, fk;
    if (bodies[k].type == JointType::kRevolute) {
      nk = Ic.I_O.col(2);
      fk = z.cross(Ic.h);
    } else {
      nk = Ic.h.cross(z);
      fk = Ic.mass * z;
    }
    (*M)(k, k) = bodies[k].type == JointType::kRevolute ? nk.z() : fk.z();
    for (int j = k; j > 0; --j) {
      fk = ws.R_PB[j] * fk;
      nk = ws.R_PB[j] * nk + ws.p_PB[j].cross(fk);
      const double m = bodies[j - 1].type == JointType::kRevolute ? nk.z() : fk.z();
      (*M)(j - 1, k) = m;
      (*M)(k, j - 1) = m;
    }
  }
  return M->allFinite() ? Status::kOk : Status::kNotFinite;
}

struct ModelInertias {
  const RobotModel& model;
  const BodyInertia& operator()(int k) const noexcept { return model.bodies()[k].inertia; }
};

struct ParameterInertias {
  const DynamicParameters& p;
  const BodyInertia& operator()(int k) const noexcept { return p.body[k]; }
};

}  // namespace

DynamicParameters DynamicParameters::Nominal(const RobotModel& model) {
  DynamicParameters p;
  for (int k = 0; k < model.dof(); ++k) p.body[k] = model.bodies()[k].inertia;
  p.viscous = model.viscous_friction();
  p.coulomb.setZero(model.dof());
  p.offset.setZero(model.dof());
  p.armature.setZero(model.dof());
  return p;
}

Status Rnea(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
            const JointVector& dq, const JointVector& ddq, const Eigen::Vector3d& gravity,
            JointVector* tau) noexcept {
  return RneaWith(model, ModelInertias{model}, [](int) { return 0.0; }, ws, q, dq, ddq, gravity, tau);
}

Status InverseDynamics(const RobotModel& model, const DynamicParameters& p, DynamicsWorkspace& ws,
                       const JointVector& q, const JointVector& dq, const JointVector& ddq,
                       JointVector* tau) noexcept {
  const int n = model.dof();
  if (p.viscous.size() != n || p.coulomb.size() != n || p.offset.size() != n || p.armature.size() != n)
    return Status::kBadSize;
  return RneaWith(
      model, ParameterInertias{p},
      [&](int k) {
        const double sign = (dq(k) > 0) - (dq(k) < 0);
        return p.viscous(k) * dq(k) + p.coulomb(k) * sign + p.offset(k) + p.armature(k) * ddq(k);
      },
      ws, q, dq, ddq, model.gravity(), tau);
}

Status MassMatrix(const RobotModel& model, const DynamicParameters& p, DynamicsWorkspace& ws,
                  const JointVector& q, JointMatrix* M) noexcept {
  if (p.armature.size() != model.dof()) return Status::kBadSize;
  const Status s = MassMatrixWith(model, ParameterInertias{p}, ws, q, M);
  if (s != Status::kOk) return s;
  for (int k = 0; k < model.dof(); ++k) (*M)(k, k) += p.armature(k);
  return Status::kOk;
}

Status InverseDynamics(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                       const JointVector& dq, const JointVector& ddq, JointVector* tau) noexcept {
  const auto& joints = model.joints();
  return RneaWith(
      model, ModelInertias{model}, [&](int k) { return joints[k].viscous_friction * dq(k); }, ws, q, dq, ddq,
      model.gravity(), tau);
}

Status GravityTorque(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                     JointVector* tau) noexcept {
  if (q.size() != model.dof()) return Status::kBadSize;
  const JointVector zero = JointVector::Zero(model.dof());
  return Rnea(model, ws, q, zero, zero, model.gravity(), tau);
}

Status MassMatrix(const RobotModel& model, DynamicsWorkspace& ws, const JointVector& q,
                  JointMatrix* M) noexcept {
  return MassMatrixWith(model, ModelInertias{model}, ws, q, M);
}

}  // namespace s4c
