#include "skillsynth/hal/mujoco/mujoco_scene.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace skillsynth::hal::mujoco {
namespace {

constexpr int kErrorSize = 1000;
// The name the text is given inside MuJoCo's virtual file system.
constexpr const char* kVfsName = "model.xml";

int requireId(const mjModel* m, int type, const char* name, const std::string& model_name,
              const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    throw std::runtime_error(model_name + ": the model has no " + what + " named '" + name + "'");
  }
  return id;
}

// Rotation of a vector by a unit quaternion (w, x, y, z), through MuJoCo.
void quatFromAxisAngle(mjtNum quat[4], const mjtNum axis[3], mjtNum angle) {
  mju_axisAngle2Quat(quat, axis, angle);
}

// Offset of element `index` of an array of `width` numbers per object.
std::ptrdiff_t at(int width, int index) {
  return static_cast<std::ptrdiff_t>(width) * static_cast<std::ptrdiff_t>(index);
}

// A ball's free joint (qpos at `qpos_adr`, 7 numbers) with its centre at
// `centre_palm_m` in the palm frame, unrotated. The palm site's pose must be
// current (mj_kinematics).
void setBallInPalm(mjData* data, int palm_site, int qpos_adr, const Vec3& centre_palm_m) {
  const mjtNum* origin = data->site_xpos + at(3, palm_site);
  const mjtNum* axes = data->site_xmat + at(9, palm_site);  // row-major: palm axes are columns
  mjtNum* q = data->qpos + qpos_adr;
  for (int r = 0; r < 3; ++r) {
    q[r] = origin[r] + axes[at(3, r)] * centre_palm_m[0] + axes[at(3, r) + 1] * centre_palm_m[1] +
           axes[at(3, r) + 2] * centre_palm_m[2];
  }
  q[3] = 1.0;
  q[4] = q[5] = q[6] = 0.0;
}

}  // namespace

MujocoScene MujocoScene::fromXml(const std::string& xml, const std::string& name) {
  // mjVFS holds 2000 file names of 1000 bytes: too large for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kVfsName, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error(name + ": cannot stage the model in MuJoCo's virtual file system");
  }
  const int index = mj_findFileVFS(vfs.get(), kVfsName);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[kErrorSize] = {0};
  mjModel* model = mj_loadXML(kVfsName, vfs.get(), error, kErrorSize);
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    throw std::runtime_error(name + ": MuJoCo: " + error);
  }
  return MujocoScene(model, name);
}

MujocoScene MujocoScene::fromFile(const std::string& path) {
  char error[kErrorSize] = {0};
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, kErrorSize);
  if (model == nullptr) {
    throw std::runtime_error(path + ": MuJoCo: " + error);
  }
  return MujocoScene(model, path);
}

MujocoScene::MujocoScene(mjModel* model, const std::string& name) : model_(model), name_(name) {
  data_ = mj_makeData(model_);
  if (data_ == nullptr) {
    release();
    throw std::runtime_error(name_ + ": MuJoCo could not allocate its data");
  }
  try {
    const char* balls[2] = {"ball_a", "ball_b"};
    for (int k = 0; k < 2; ++k) {
      ball_body_[k] = requireId(model_, mjOBJ_BODY, balls[k], name_, "body");
      const int jnt = model_->body_jntadr[ball_body_[k]];
      if (jnt < 0 || model_->jnt_type[jnt] != mjJNT_FREE ||
          model_->body_geomnum[ball_body_[k]] != 1 ||
          model_->geom_type[model_->body_geomadr[ball_body_[k]]] != mjGEOM_SPHERE) {
        throw std::runtime_error(name_ + ": body '" + balls[k] +
                                 "' must be a free body with one sphere geom");
      }
      ball_qpos_[k] = model_->jnt_qposadr[jnt];
      ball_dof_[k] = model_->jnt_dofadr[jnt];
      for (int d = 0; d < 6; ++d) {
        ball_damping_[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] =
            model_->dof_damping[ball_dof_[k] + d];
      }
      ball_geom_[k] = model_->body_geomadr[ball_body_[k]];
    }
    hand_body_ = requireId(model_, mjOBJ_BODY, "hand", name_, "body");
    palm_site_ = requireId(model_, mjOBJ_SITE, "palm_centre", name_, "site");
  } catch (...) {
    release();
    throw;
  }
  mj_forward(model_, data_);
}

MujocoScene::MujocoScene(MujocoScene&& other) noexcept {
  *this = std::move(other);
}

MujocoScene& MujocoScene::operator=(MujocoScene&& other) noexcept {
  if (this != &other) {
    release();
    model_ = std::exchange(other.model_, nullptr);
    data_ = std::exchange(other.data_, nullptr);
    name_ = std::move(other.name_);
    ball_body_ = other.ball_body_;
    ball_geom_ = other.ball_geom_;
    ball_qpos_ = other.ball_qpos_;
    ball_dof_ = other.ball_dof_;
    ball_damping_ = other.ball_damping_;
    hand_body_ = other.hand_body_;
    palm_site_ = other.palm_site_;
    bad_qacc_at_start_ = other.bad_qacc_at_start_;
  }
  return *this;
}

MujocoScene::~MujocoScene() {
  release();
}

void MujocoScene::release() noexcept {
  if (data_ != nullptr) {
    mj_deleteData(data_);
    data_ = nullptr;
  }
  if (model_ != nullptr) {
    mj_deleteModel(model_);
    model_ = nullptr;
  }
}

void MujocoScene::perturb(const ScenePerturbation& p) {
  if (!(p.ball_radius_scale > 0.0) || !(p.ball_mass_scale > 0.0) ||
      !(p.ball_friction_scale > 0.0)) {
    throw std::invalid_argument(name_ + ": perturbation scales must be > 0");
  }
  for (int k = 0; k < 2; ++k) {
    const int g = ball_geom_[k];
    const int b = ball_body_[k];
    model_->geom_size[at(3, g)] *= p.ball_radius_scale;
    model_->geom_rbound[g] *= p.ball_radius_scale;
    model_->body_mass[b] *= p.ball_mass_scale;
    // A solid sphere: I = 2/5 m r^2.
    const double r = model_->geom_size[at(3, g)];
    const double inertia = 0.4 * model_->body_mass[b] * r * r;
    for (int a = 0; a < 3; ++a) {
      model_->body_inertia[at(3, b) + a] = inertia;
    }
    model_->geom_friction[at(3, g)] *= p.ball_friction_scale;
  }
  if (p.extra_tilt_rad != 0.0) {
    // Turn about the hand's own y axis (the fingertip-down direction of the
    // tilt): q_new = q_old * q_y(angle).
    const mjtNum axis[3] = {0.0, 1.0, 0.0};
    mjtNum turn[4];
    quatFromAxisAngle(turn, axis, p.extra_tilt_rad);
    mjtNum result[4];
    mju_mulQuat(result, model_->body_quat + at(4, hand_body_), turn);
    mju_copy4(model_->body_quat + at(4, hand_body_), result);
  }
  mj_setConst(model_, data_);
  mj_forward(model_, data_);
}

void MujocoScene::reset(const std::array<Vec3, 2>& ball_start_palm_m) {
  mj_resetData(model_, data_);
  mj_kinematics(model_, data_);
  for (int k = 0; k < 2; ++k) {
    const Vec3& s = ball_start_palm_m[static_cast<std::size_t>(k)];
    setBallInPalm(data_, palm_site_, ball_qpos_[static_cast<std::size_t>(k)],
                  Vec3{s[0], s[1], s[2] + ballRadiusM(k)});
  }
  mj_forward(model_, data_);
  bad_qacc_at_start_ = data_->warning[mjWARN_BADQACC].number;
}

void MujocoScene::placeBall(int ball, const Vec3& centre_palm_m) {
  if (ball < 0 || ball > 1) {
    throw std::out_of_range(name_ + ": placeBall: no ball " + std::to_string(ball));
  }
  mj_kinematics(model_, data_);
  setBallInPalm(data_, palm_site_, ball_qpos_[static_cast<std::size_t>(ball)], centre_palm_m);
  for (int d = 0; d < 6; ++d) {
    data_->qvel[ball_dof_[ball] + d] = 0.0;
  }
  mj_forward(model_, data_);
}

double MujocoScene::ballClearanceM(int ball, double probe_m) {
  if (ball < 0 || ball > 1) {
    throw std::out_of_range(name_ + ": ballClearanceM: no ball " + std::to_string(ball));
  }
  const int g = ball_geom_[ball];
  const mjtNum margin = model_->geom_margin[g];
  // A pair's margin is the larger of its geoms': every geom within probe_m of
  // this ball then makes a contact whose dist is the signed distance.
  model_->geom_margin[g] = probe_m;
  mj_forward(model_, data_);
  double nearest = probe_m;
  for (int c = 0; c < data_->ncon; ++c) {
    const mjContact& con = data_->contact[c];
    if (con.geom1 == g || con.geom2 == g) {
      nearest = std::min(nearest, static_cast<double>(con.dist));
    }
  }
  model_->geom_margin[g] = margin;
  mj_forward(model_, data_);
  return nearest;
}

void MujocoScene::holdBalls(double time_constant_s) noexcept {
  for (int k = 0; k < 2; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const int b = ball_body_[k];
    for (int d = 0; d < 6; ++d) {
      // Free joint dofs: 3 translations, then 3 rotations about the body frame.
      const double inertia = d < 3 ? model_->body_mass[b] : model_->body_inertia[at(3, b) + d - 3];
      model_->dof_damping[ball_dof_[k] + d] = time_constant_s > 0.0
                                                  ? inertia / time_constant_s
                                                  : ball_damping_[ks][static_cast<std::size_t>(d)];
    }
  }
}

double MujocoScene::ballSpeedMps(int ball) const noexcept {
  const mjtNum* v = data_->qvel + ball_dof_[std::clamp(ball, 0, 1)];
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

bool MujocoScene::step() noexcept {
  mj_step(model_, data_);
  return data_->warning[mjWARN_BADQACC].number == bad_qacc_at_start_;
}

int MujocoScene::qposAddress(const std::string& joint) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, joint.c_str());
  if (id < 0 || model_->jnt_type[id] != mjJNT_HINGE) {
    throw std::out_of_range(name_ + ": no hinge joint named '" + joint + "'");
  }
  return model_->jnt_qposadr[id];
}

int MujocoScene::dofAddress(const std::string& joint) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, joint.c_str());
  if (id < 0 || model_->jnt_type[id] != mjJNT_HINGE) {
    throw std::out_of_range(name_ + ": no hinge joint named '" + joint + "'");
  }
  return model_->jnt_dofadr[id];
}

double MujocoScene::timestepS() const noexcept {
  return model_->opt.timestep;
}

double MujocoScene::timeS() const noexcept {
  return data_->time;
}

Vec3 MujocoScene::ballInPalm(int ball) const noexcept {
  const int k = std::clamp(ball, 0, 1);
  const mjtNum* origin = data_->site_xpos + at(3, palm_site_);
  const mjtNum* axes = data_->site_xmat + at(9, palm_site_);
  const mjtNum* p = data_->xpos + at(3, ball_body_[k]);
  const double d[3] = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
  Vec3 out{};
  for (int c = 0; c < 3; ++c) {
    out[static_cast<std::size_t>(c)] = axes[c] * d[0] + axes[3 + c] * d[1] + axes[6 + c] * d[2];
  }
  return out;
}

double MujocoScene::ballRadiusM(int ball) const noexcept {
  return model_->geom_size[at(3, ball_geom_[std::clamp(ball, 0, 1)])];
}

double MujocoScene::maxPenetrationM() const noexcept {
  double deepest = 0.0;
  for (int c = 0; c < data_->ncon; ++c) {
    deepest = std::max(deepest, -static_cast<double>(data_->contact[c].dist));
  }
  return deepest;
}

int MujocoScene::contactCount() const noexcept {
  return data_->ncon;
}

}  // namespace skillsynth::hal::mujoco
