// SPDX-License-Identifier: Apache-2.0
#include "sdh/sim/simulator.hpp"

#include "sdh/sdh_axes.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sdh::sim {
namespace {

constexpr double kMm = 1000.0;  // m → mm
/// SDH2 axis of each simulated joint: planar finger f, part p (0 proximal, 1 distal), the core's mapping.
constexpr const auto& kAxisOf = kFingerAxes;
/// DSACON32m matrix of planar finger f's part p: SDH2 finger 0 or 2, matrix finger·2 + part.
constexpr int matrix_of(int finger, int part) { return (finger == 0 ? 0 : 2) * 2 + part; }

struct PadGeomInfo {
  int finger = -1;
  int part = 0;
};

}  // namespace

struct Simulator::Handles {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjData* trial = nullptr;  ///< the trial release's scratch copy of data
  int object_geom = -1;
  int object_body = -1;
  std::array<int, 3> object_qpos{};
  std::array<int, 3> object_dof{};
  std::array<std::array<int, 2>, 2> joint_qpos{};
  std::array<std::array<int, 2>, 2> joint_dof{};
  std::array<std::array<int, 2>, 2> actuator{};
  std::vector<PadGeomInfo> pad_of_geom;
  ~Handles() {
    if (trial != nullptr) mj_deleteData(trial);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

namespace {

mjModel* load_model(const std::string& xml) {
  // mjVFS holds 2000 file names inline (2 MB): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "sdh2.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot make the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo rejected the generated model: ") + error);
  return m;
}

int id_of(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("generated model lacks " + name);
  return id;
}

}  // namespace

Simulator::Simulator(const Scenario& scenario, const SimConfig& config)
    : config_(config),
      mjcf_(make_mjcf(config.hand, scenario.object, config.model)),
      h_(std::make_unique<Handles>()),
      controller_(config.limits, config.start_rad),
      tactile_(config.hand, config.calibration, config.tactile, config.seed),
      rng_(config.seed + 1),
      current_limit_a_{} {
  current_limit_a_.fill(config.current_limit_a);
  h_->model = load_model(mjcf_);
  h_->data = mj_makeData(h_->model);
  if (config.trial_release) h_->trial = mj_makeData(h_->model);
  const mjModel* m = h_->model;
  h_->object_geom = id_of(m, mjOBJ_GEOM, "object");
  h_->object_body = id_of(m, mjOBJ_BODY, kObjectBody);
  for (int k = 0; k < 3; ++k) {
    const int j = id_of(m, mjOBJ_JOINT, kObjectJoints[k]);
    h_->object_qpos[k] = m->jnt_qposadr[j];
    h_->object_dof[k] = m->jnt_dofadr[j];
  }
  h_->pad_of_geom.assign(static_cast<std::size_t>(m->ngeom), PadGeomInfo{});
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 2; ++p) {
      const std::string name = finger_name(f, p == 0 ? "proximal" : "distal");
      const int j = id_of(m, mjOBJ_JOINT, name);
      h_->joint_qpos[f][p] = m->jnt_qposadr[j];
      h_->joint_dof[f][p] = m->jnt_dofadr[j];
      h_->actuator[f][p] = id_of(m, mjOBJ_ACTUATOR, name);
      h_->data->qpos[h_->joint_qpos[f][p]] = config.start_rad[kAxisOf[f][p]];
      for (int k = 0;; ++k) {
        const int g = mj_name2id(m, mjOBJ_GEOM, (name + "_pad" + std::to_string(k)).c_str());
        if (g < 0) break;
        h_->pad_of_geom[g] = {f, p};
      }
    }
  }
  const ObjectSpec& o = scenario.object;
  fixture_pose_ = {o.x_mm / kMm, o.z_mm / kMm, o.angle_rad};
  for (int k = 0; k < 3; ++k) h_->data->qpos[h_->object_qpos[k]] = fixture_pose_[k];
  mj_forward(h_->model, h_->data);
  jac_a_.resize(static_cast<std::size_t>(3 * m->nv));
  jac_b_.resize(static_cast<std::size_t>(3 * m->nv));
  read_contacts();
  add_pad_loads_to_truth();
}

Simulator::~Simulator() = default;

void Simulator::step(double dt_s) {
  const double ts = h_->model->opt.timestep;
  carry_s_ += dt_s;
  while (carry_s_ >= ts - 1e-12) {
    carry_s_ -= ts;
    physics_step();
  }
}

void Simulator::apply_servo(mjData* d, bool frozen) const {
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 2; ++p) {
      const int axis = kAxisOf[f][p];
      const double error = controller_.reference_rad(axis) - d->qpos[h_->joint_qpos[f][p]];
      const double reference_rate = frozen ? 0.0 : controller_.reference_velocity_rad_s(axis);
      const double rate_error = reference_rate - d->qvel[h_->joint_dof[f][p]];
      const double limit = config_.servo.torque_at_full_current_nm[p] * std::clamp(current_limit_a_[axis], 0.0, 1.0);
      const double torque =
          config_.servo.stiffness_nm_per_rad[p] * error + config_.servo.damping_nm_s_per_rad[p] * rate_error;
      d->ctrl[h_->actuator[f][p]] = std::clamp(torque, -limit, limit);
    }
  }
}

void Simulator::physics_step() {
  const double ts = h_->model->opt.timestep;
  controller_.advance(ts);
  apply_servo(h_->data, false);
  mj_step(h_->model, h_->data);
  if (!truth_.released) {
    // The hand-over: someone holds the object still until both fingers have it.
    mjData* d = h_->data;
    for (int k = 0; k < 3; ++k) {
      d->qpos[h_->object_qpos[k]] = fixture_pose_[k];
      d->qvel[h_->object_dof[k]] = 0.0;
    }
  }
  truth_.time_s += ts;
  read_contacts();
  update_drop(ts);  // on the object's contacts: a weight on a pad is no grip on the object
  add_pad_loads_to_truth();
  tactile_.advance(ts);
}

double Simulator::pad_load_centre_mm() const {
  // The texel row in the middle of the flat part, where a pad facing up is level.
  const double pitch_mm = config_.hand.distal_pad.pitch_mm;
  return (std::floor(0.5 * config_.hand.tip_pad.flat_length_mm / pitch_mm) + 0.5) * pitch_mm;
}

void Simulator::add_pad_loads_to_sensor() {
  const double centre_mm = pad_load_centre_mm();
  // Line loads 0.5 mm apart: with the elastomer's blur (0.7 mm) an even pressure.
  const int lines = std::max(1, static_cast<int>(std::lround(config_.pad_load_footprint_mm / 0.5)));
  for (int f = 0; f < 2; ++f) {
    const double load_n = config_.pad_load_n[f];
    if (load_n <= 0.0) continue;
    for (int k = 0; k < lines; ++k) {
      const double along_mm = centre_mm + config_.pad_load_footprint_mm * ((k + 0.5) / lines - 0.5);
      tactile_.add_load(matrix_of(f, 1), along_mm, load_n / lines);
    }
  }
}

void Simulator::add_pad_loads_to_truth() {
  const double centre_mm = pad_load_centre_mm();
  for (int f = 0; f < 2; ++f) {
    const double load_n = config_.pad_load_n[f];
    if (load_n <= 0.0) continue;
    PadTruth& t = truth_.pads[f * 2 + 1];
    t.along_mm = (t.along_mm * t.normal_force_n + centre_mm * load_n) / (t.normal_force_n + load_n);
    t.normal_force_n += load_n;
    t.contact = true;
  }
}

void Simulator::read_contacts() {
  const mjModel* m = h_->model;
  mjData* d = h_->data;
  tactile_.clear_loads();
  std::array<PadTruth, kTruthPads> pads{};
  std::array<double, kTruthPads> slip_weighted{};
  std::array<std::array<double, 3>, kTruthPads> tangential{};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int other = c.geom1 == h_->object_geom ? c.geom2 : (c.geom2 == h_->object_geom ? c.geom1 : -1);
    if (other < 0 || h_->pad_of_geom[other].finger < 0) continue;
    const PadGeomInfo pad = h_->pad_of_geom[other];
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    const double normal_n = f[0];
    if (normal_n <= 0.0) continue;
    const int body = m->geom_bodyid[other];
    // Contact point in the pad's body frame: local = Rᵀ (p − origin), xmat row-major.
    const mjtNum* R = d->xmat + 9 * body;
    const mjtNum* o = d->xpos + 3 * body;
    const double rel[3] = {c.pos[0] - o[0], c.pos[1] - o[1], c.pos[2] - o[2]};
    const double local_x_mm = (R[0] * rel[0] + R[3] * rel[1] + R[6] * rel[2]) * kMm;
    const double local_z_mm = (R[2] * rel[0] + R[5] * rel[1] + R[8] * rel[2]) * kMm;
    const double along_mm = pad.part == 1 ? distal_along_mm(config_.hand.tip_pad, local_x_mm, local_z_mm)
                                          : proximal_along_mm(config_.model.proximal_pad, local_z_mm);
    tactile_.add_load(matrix_of(pad.finger, pad.part), along_mm, normal_n);

    // Sliding speed: the object's point velocity relative to the pad's, tangential part.
    mj_jac(m, d, jac_a_.data(), nullptr, c.pos, h_->object_body);
    mj_jac(m, d, jac_b_.data(), nullptr, c.pos, body);
    double v[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < m->nv; ++k) v[r] += (jac_a_[r * m->nv + k] - jac_b_[r * m->nv + k]) * d->qvel[k];
    }
    const double vn = v[0] * c.frame[0] + v[1] * c.frame[1] + v[2] * c.frame[2];
    const double slip_m_s = std::sqrt(std::max(0.0, v[0] * v[0] + v[1] * v[1] + v[2] * v[2] - vn * vn));

    const int k = pad.finger * 2 + pad.part;
    PadTruth& t = pads[k];
    t.contact = true;
    t.normal_force_n += normal_n;
    t.point_x_mm += normal_n * c.pos[0] * kMm;
    t.point_z_mm += normal_n * c.pos[2] * kMm;
    t.along_mm += normal_n * along_mm;
    slip_weighted[k] += normal_n * slip_m_s * kMm;
    for (int r = 0; r < 3; ++r) tangential[k][r] += f[1] * c.frame[3 + r] + f[2] * c.frame[6 + r];
  }
  for (int k = 0; k < kTruthPads; ++k) {
    PadTruth& t = pads[k];
    if (!t.contact) continue;
    t.point_x_mm /= t.normal_force_n;
    t.point_z_mm /= t.normal_force_n;
    t.along_mm /= t.normal_force_n;
    t.slip_mm_s = slip_weighted[k] / t.normal_force_n;
    t.tangential_force_n = std::hypot(tangential[k][0], tangential[k][2]);
  }
  const double follow = std::min(1.0, m->opt.timestep / kSustainedForceS);
  for (int k = 0; k < kTruthPads; ++k) {
    const double before = truth_.pads[k].sustained_force_n;
    pads[k].sustained_force_n = before + follow * (pads[k].normal_force_n - before);
  }
  truth_.pads = pads;
  add_pad_loads_to_sensor();
  truth_.object_x_mm = d->qpos[h_->object_qpos[0]] * kMm;
  truth_.object_z_mm = d->qpos[h_->object_qpos[1]] * kMm;
  truth_.object_angle_rad = d->qpos[h_->object_qpos[2]];
}

void Simulator::update_drop(double dt_s) {
  const auto finger_force = [&](int f) {
    return truth_.pads[f * 2].normal_force_n + truth_.pads[f * 2 + 1].normal_force_n;
  };
  if (!truth_.released) {
    const double follow = std::min(1.0, dt_s / config_.release_average_s);
    for (int f = 0; f < 2; ++f) grip_force_n_[f] += follow * (finger_force(f) - grip_force_n_[f]);
    const auto both_at = [&](double force_n) { return grip_force_n_[0] >= force_n && grip_force_n_[1] >= force_n; };
    const bool touched = both_at(config_.release_force_n);
    touched_s_ = touched ? touched_s_ + dt_s : 0.0;
    const bool gripped = touched_s_ >= config_.release_average_s;
    if (patience_s_ >= 0.0) {
      patience_s_ += dt_s;
    } else if (gripped) {
      patience_s_ = 0.0;
    }
    since_trial_s_ += dt_s;
    bool let_go = patience_s_ >= config_.release_patience_s && touched;
    if (!config_.trial_release) {
      let_go = let_go || gripped;
    } else if (!let_go && gripped && fingers_still() && since_trial_s_ >= config_.trial_interval_s - 1e-9) {
      since_trial_s_ = 0.0;
      let_go = trial_holds();
    }
    if (let_go) {
      truth_.released = true;
      release_z_mm_ = truth_.object_z_mm;
    }
    return;
  }
  if (truth_.dropped) return;
  bool lost = truth_.object_z_mm < release_z_mm_ - config_.drop_distance_mm;
  for (int f = 0; f < 2; ++f) {
    no_contact_s_[f] = finger_force(f) > 0.0 ? 0.0 : no_contact_s_[f] + dt_s;
    lost = lost || no_contact_s_[f] >= config_.drop_no_contact_s;
  }
  if (lost) {
    truth_.dropped = true;
    truth_.dropped_at_s = truth_.time_s;
  }
}

void Simulator::set_powered(const std::array<bool, kAxes>& powered) {
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 2; ++p) {
      // MuJoCo's dry joint friction: it holds the joint still up to the torque, as a gearbox does.
      h_->model->dof_frictionloss[h_->joint_dof[f][p]] =
          powered[static_cast<std::size_t>(kAxisOf[f][p])] ? 0.0 : config_.servo.unpowered_holding_torque_nm[p];
    }
  }
}

void Simulator::hold_where_it_is(int axis) {
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 2; ++p) {
      if (kAxisOf[f][p] == axis) controller_.hold_at(axis, h_->data->qpos[h_->joint_qpos[f][p]]);
    }
  }
}

bool Simulator::fingers_still() const {
  for (const auto& finger : kAxisOf) {
    for (const int axis : finger) {
      if (controller_.reference_velocity_rad_s(axis) != 0.0) return false;
    }
  }
  return true;
}

bool Simulator::trial_holds() {
  ++release_trials_;
  const mjModel* m = h_->model;
  mjData* t = h_->trial;
  mj_copyData(t, m, h_->data);
  const auto pose = [&] {
    return std::array<double, 3>{t->qpos[h_->object_qpos[0]], t->qpos[h_->object_qpos[1]], t->qpos[h_->object_qpos[2]]};
  };
  const long steps = std::max(2L, std::lround(config_.trial_duration_s / m->opt.timestep));
  const long half = steps / 2;
  std::array<double, 3> settled{};
  for (long i = 1; i <= steps; ++i) {
    apply_servo(t, true);
    mj_step(m, t);
    if (i < half) continue;  // the first half: the object settles into the grip
    const std::array<double, 3> now = pose();
    if (i == half) {
      settled = now;
      continue;
    }
    const double moved_mm = std::hypot(now[0] - settled[0], now[1] - settled[1]) * kMm;
    if (moved_mm >= config_.trial_tolerance_mm || std::abs(now[2] - settled[2]) >= config_.trial_tolerance_rad) {
      return false;
    }
  }
  return true;
}

JointReadings Simulator::joint_readings() {
  JointReadings r;
  for (int a = 0; a < kAxes; ++a) {
    r.angle_rad[a] = controller_.reference_rad(a);
    r.velocity_rad_s[a] = controller_.reference_velocity_rad_s(a);
    r.state[a] = controller_.state(a);
  }
  const double q = config_.encoder_resolution_rad;
  for (int f = 0; f < 2; ++f) {
    for (int p = 0; p < 2; ++p) {
      const double angle = h_->data->qpos[h_->joint_qpos[f][p]] + config_.encoder_noise_rad * noise_(rng_);
      r.angle_rad[kAxisOf[f][p]] = q > 0.0 ? std::round(angle / q) * q : angle;
      r.velocity_rad_s[kAxisOf[f][p]] = h_->data->qvel[h_->joint_dof[f][p]];
    }
  }
  return r;
}

}  // namespace sdh::sim
