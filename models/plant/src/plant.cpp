#include <cmath>
#include <stdexcept>

#include "plant_model.hpp"

using namespace SimTK;

namespace upright {

namespace {

constexpr double kGravity_m_s2 = standard_gravity_m_s2;

// Pin mobilizers turn about their frames' z axis; this frame puts that axis
// along the parent's +y (the axle), so positive angles lean or roll forward.
const Rotation kAxleFrame(-Pi / 2, XAxis);

Vec6 pack(const WheelCommand& c) {
  return Vec6(c.command_angle_rad, c.command_rate_rad_s, c.command_t0_s, c.duty, c.torque_N_m, c.accel_rad_s2);
}

WheelCommand unpack(const Vec6& v) {
  WheelCommand c;
  c.command_angle_rad = v[0];
  c.command_rate_rad_s = v[1];
  c.command_t0_s = v[2];
  c.duty = v[3];
  c.torque_N_m = v[4];
  c.accel_rad_s2 = v[5];
  return c;
}

}  // namespace

// The two motors, as torques between body and wheel on each wheel's pin. It
// also owns the discrete state variables holding the wheel commands.
class WheelMotors : public Force::Custom::Implementation {
 public:
  explicit WheelMotors(const Plant::Model& model) : model_(model) {}

  void calcForce(const State& state, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const override {
    if (model_.kind == MotorKind::ideal || !model_.options.motors_enabled) return;
    for (int wheel = 0; wheel < 2; ++wheel)
      model_.wheels[wheel].applyOneMobilityForce(state, MobilizerUIndex(0), model_.wheel_torque_N_m(state, wheel),
                                                 mobilityForces);
  }

  Real calcPotentialEnergy(const State&) const override { return 0; }

  void realizeTopology(State& state) const override {
    for (int wheel = 0; wheel < 2; ++wheel)
      command_index_[wheel] =
          model_.matter.allocateDiscreteVariable(state, Stage::Dynamics, new Value<Vec6>(Vec6(0)));
  }

  WheelCommand command(const State& state, int wheel) const {
    return unpack(Value<Vec6>::downcast(model_.matter.getDiscreteVariable(state, command_index_[wheel])));
  }

  void set_command(State& state, int wheel, const WheelCommand& command) const {
    Value<Vec6>::updDowncast(model_.matter.updDiscreteVariable(state, command_index_[wheel])) = pack(command);
  }

 private:
  const Plant::Model& model_;
  mutable DiscreteVariableIndex command_index_[2];
};

// The kinematic wheel: its acceleration relative to the body is whatever the
// command says, at whatever torque that takes.
class PrescribedWheelAcceleration : public Motion::Custom::Implementation {
 public:
  PrescribedWheelAcceleration(const Plant::Model& model, int wheel) : model_(model), wheel_(wheel) {}

  Motion::Level getLevel(const State&) const override { return Motion::Acceleration; }

  void calcPrescribedAcceleration(const State& state, int nu, Real* udot) const override {
    for (int i = 0; i < nu; ++i) udot[i] = 0;
    udot[0] = model_.command(state, wheel_).accel_rad_s2;
  }

 private:
  const Plant::Model& model_;
  int wheel_;
};

// Rolling without slip on a flat floor, for both wheels at once, written
// directly in the mobilities (three nonholonomic equations):
//   forward: v_fwd - R*theta_dot - R*(wL + wR)/2 = 0   (mean rolling)
//   lateral: v_lat = 0                                 (no side slip)
//   yaw:     yaw_rate - R*(wR - wL)/track = 0          (differential rolling)
// with v_fwd, v_lat the base velocity along and across its heading. This is
// the same set of equations as a NoSlip1D at each contact (forward) plus
// one lateral NoSlip1D, combined; one element instead of three costs a
// fraction of the constraint bookkeeping per evaluation.
class RollingContacts : public Constraint::Custom::Implementation {
 public:
  RollingContacts(SimbodyMatterSubsystem& matter, const MobilizedBody& base, const MobilizedBody& body,
                  const MobilizedBody& left, const MobilizedBody& right, double wheel_radius_m, double track_m)
      : Implementation(matter, 0, 3, 0), base_body_(base), R_(wheel_radius_m), track_(track_m) {
    base_ = addConstrainedMobilizer(base);
    body_ = addConstrainedMobilizer(body);
    wheel_[0] = addConstrainedMobilizer(left);
    wheel_[1] = addConstrainedMobilizer(right);
  }
  Implementation* clone() const override { return new RollingContacts(*this); }

  void calcVelocityErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                          const Array_<Real, ConstrainedUIndex>& u, Array_<Real>& verr) const override {
    const Slots& k = slots(state);
    const double yaw = base_body_.getOneQ(state, MobilizerQIndex(0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    verr[0] = c * u[k.vx] + s * u[k.vy] - R_ * u[k.pitch] - 0.5 * R_ * (u[k.left] + u[k.right]);
    verr[1] = -s * u[k.vx] + c * u[k.vy];
    verr[2] = u[k.yaw] - R_ * (u[k.right] - u[k.left]) / track_;
  }

  void calcVelocityDotErrors(const State& state, const Array_<SpatialVec, ConstrainedBodyIndex>&,
                             const Array_<Real, ConstrainedUIndex>& udot, Array_<Real>& vaerr) const override {
    const Slots& k = slots(state);
    const double yaw = base_body_.getOneQ(state, MobilizerQIndex(0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double yaw_rate = base_body_.getOneU(state, MobilizerUIndex(0));
    const double vx = base_body_.getOneU(state, MobilizerUIndex(1));
    const double vy = base_body_.getOneU(state, MobilizerUIndex(2));
    vaerr[0] = c * udot[k.vx] + s * udot[k.vy] + yaw_rate * (-s * vx + c * vy) - R_ * udot[k.pitch] -
               0.5 * R_ * (udot[k.left] + udot[k.right]);
    vaerr[1] = -s * udot[k.vx] + c * udot[k.vy] - yaw_rate * (c * vx + s * vy);
    vaerr[2] = udot[k.yaw] - R_ * (udot[k.right] - udot[k.left]) / track_;
  }

  // The transpose of the velocity-error Jacobian applied to the multipliers.
  void addInVelocityConstraintForces(const State& state, const Array_<Real>& lambda,
                                     Array_<SpatialVec, ConstrainedBodyIndex>&,
                                     Array_<Real, ConstrainedUIndex>& f) const override {
    const Slots& k = slots(state);
    const double yaw = base_body_.getOneQ(state, MobilizerQIndex(0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    f[k.vx] += c * lambda[0] - s * lambda[1];
    f[k.vy] += s * lambda[0] + c * lambda[1];
    f[k.yaw] += lambda[2];
    f[k.pitch] += -R_ * lambda[0];
    f[k.left] += -0.5 * R_ * lambda[0] + R_ / track_ * lambda[2];
    f[k.right] += -0.5 * R_ * lambda[0] - R_ / track_ * lambda[2];
  }

 private:
  // Where each mobility sits in the constrained-u arrays. The layout is fixed
  // by the topology; it is looked up once because Simbody's per-call lookups
  // were a third of the cost of an evaluation.
  struct Slots {
    ConstrainedUIndex yaw, vx, vy, pitch, left, right;
  };
  const Slots& slots(const State& state) const {
    if (!slots_ready_) {
      Array_<Real, ConstrainedUIndex> probe(base_body_.getNumU(state) + 3);  // + pitch and two wheels
      for (ConstrainedUIndex i(0); i < probe.size(); ++i) probe[i] = i;
      auto at = [&](ConstrainedMobilizerIndex mobilizer, int which) {
        return ConstrainedUIndex(static_cast<int>(getOneU(state, probe, mobilizer, MobilizerUIndex(which))));
      };
      slots_ = Slots{at(base_, 0), at(base_, 1), at(base_, 2), at(body_, 0), at(wheel_[0], 0), at(wheel_[1], 0)};
      slots_ready_ = true;
    }
    return slots_;
  }

  MobilizedBody base_body_;
  double R_, track_;
  ConstrainedMobilizerIndex base_, body_, wheel_[2];
  mutable Slots slots_;
  mutable bool slots_ready_ = false;
};

// The fallen robot's chassis on the floor: its top (a point on the body's
// axis at BodySpec::chassis_top_m above the axle) pressed into the floor
// plane meets a penalty spring-damper with regularised Coulomb friction, the
// compliant contact of Simbody's examples written out for one point. Above
// the floor it adds nothing, not even a zero, so a robot that never falls
// runs bit for bit as without it.
//
// Stiffness and damping are set through the mode they make: the chassis
// about the axle (its inertia there) on the contact spring at the top's
// lever, rings at kContactFrequency_Hz, critically damped. 50 Hz is a tenth
// of the fixed 1 ms Euler step's Nyquist (omega h = 0.31, stable to 2), and
// the seed robot then sinks 0.04 deg into the floor at rest.
class FloorContact : public Force::Custom::Implementation {
 public:
  static constexpr double kContactFrequency_Hz = 50;
  static constexpr double kDampingRatio = 1;
  static constexpr double kFrictionCoefficient = 0.5;  // estimate: hardboard or a LiPo's wrap on a floor
  // Below this slip speed friction is viscous (regularised Coulomb): the
  // seed's lying weight gives 230 N s/m on about 1 kg, 0.23 per 1 ms step.
  static constexpr double kSlipSpeed_m_s = 0.01;

  FloorContact(const MobilizedBody& body, const RobotSpec& spec)
      : body_(body), top_(0, 0, spec.body.chassis_top_m()) {
    const BodySpec& b = spec.body;
    const double inertia_about_axle = b.pitch_inertia_kg_m2 + b.mass_kg * b.com_height_m * b.com_height_m;
    // Lying, the top is this far from the axle along the floor: a tilt
    // change moves it vertically by lever x angle.
    const double radius = spec.wheels.radius_m(), top = spec.body.chassis_top_m();
    const double lever_m = std::sqrt(std::max(top * top - radius * radius, 1e-6 * top * top));
    const double omega = 2 * Pi * kContactFrequency_Hz;
    stiffness_N_m_ = inertia_about_axle * omega * omega / (lever_m * lever_m);
    damping_N_s_m_ = 2 * kDampingRatio * omega * inertia_about_axle / (lever_m * lever_m);
  }

  void calcForce(const State& state, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&, Vector&) const override {
    const double depth_m = -body_.findStationLocationInGround(state, top_)[ZAxis];
    if (!(depth_m > 0)) return;
    const Vec3 velocity = body_.findStationVelocityInGround(state, top_);
    const double normal_N = stiffness_N_m_ * depth_m - damping_N_s_m_ * velocity[ZAxis];
    if (!(normal_N > 0)) return;  // leaving the floor faster than the spring: the damper does not pull
    const Vec3 slip(velocity[XAxis], velocity[YAxis], 0);
    const double friction_per_speed = kFrictionCoefficient * normal_N / std::max(slip.norm(), kSlipSpeed_m_s);
    body_.applyForceToBodyPoint(state, top_, Vec3(0, 0, normal_N) - friction_per_speed * slip, bodyForces);
  }

  Real calcPotentialEnergy(const State& state) const override {
    const double depth_m = -body_.findStationLocationInGround(state, top_)[ZAxis];
    return depth_m > 0 ? 0.5 * stiffness_N_m_ * depth_m * depth_m : 0;
  }

 private:
  MobilizedBody body_;
  Vec3 top_;
  double stiffness_N_m_ = 0, damping_N_s_m_ = 0;
};

MotorKind motor_kind(const RobotSpec& spec, const PlantOptions& options) {
  switch (options.drive) {
    case WheelDrive::ideal: return MotorKind::ideal;
    case WheelDrive::torque: return MotorKind::torque;
    case WheelDrive::actuator: break;
  }
  return spec.actuator.type == ActuatorType::stepper ? MotorKind::stepper : MotorKind::dc_motor;
}

// ------------------------------------------------------------------ the model

Plant::Model::Model(const RobotSpec& robot, PlantOptions plant_options, MotorKind motor_kind)
    : spec(robot), options(plant_options), kind(motor_kind), matter(system), forces(system) {
  if (spec.actuator.type == ActuatorType::stepper) stepper = StepperLaw::from_spec(spec.actuator);
  else dc_motor = DcMotorLaw::from_spec(spec.actuator);
  wheel_radius_m = spec.wheels.radius_m();
  half_track_m = 0.5 * spec.body.track_width_m;
  const double R = wheel_radius_m;

  Force::Gravity(forces, matter, -ZAxis, kGravity_m_s2);

  // Chassis: everything that pitches with the body, CoM above the axle.
  const BodySpec& b = spec.body;
  const Vec3 com(0, 0, b.com_height_m);
  const Inertia central(b.roll_inertia_kg_m2, b.pitch_inertia_kg_m2, b.yaw_inertia_kg_m2);
  const Body::Rigid chassis(MassProperties(b.mass_kg, com, central.shiftFromMassCenter(-com, b.mass_kg)));

  // Wheel: a disc; the motor's rotor turns with it (direct drive) or geared
  // (its inertia reflected through the gear ratio squared).
  const WheelSpec& w = spec.wheels;
  double rotor_inertia = 0;
  if (spec.actuator.type == ActuatorType::stepper) rotor_inertia = spec.actuator.stepper.rotor_inertia_kg_m2;
  else rotor_inertia = spec.actuator.dc_motor.rotor_inertia_kg_m2 * spec.actuator.dc_motor.gear_ratio *
                       spec.actuator.dc_motor.gear_ratio;
  // The rotor, counted as a thin disc on the axle, also adds half its axial
  // inertia about the diameters (and keeps the inertia physically valid).
  const double diametral = w.mass_kg * (3 * R * R + w.thickness_m * w.thickness_m) / 12 + 0.5 * rotor_inertia;
  const Body::Rigid wheel_body(
      MassProperties(w.mass_kg, Vec3(0), Inertia(diametral, w.axial_inertia_kg_m2() + rotor_inertia, diametral)));

  if (options.mount == Mount::floor) {
    base = MobilizedBody::Planar(matter.Ground(), Transform(Vec3(0, 0, R)), Body::Massless(), Transform());
    body = MobilizedBody::Pin(base, Transform(kAxleFrame), chassis, Transform(kAxleFrame));
  } else {
    body = MobilizedBody::Weld(matter.Ground(), Transform(Vec3(0, 0, R)), chassis, Transform());
  }
  const double side[2] = {+half_track_m, -half_track_m};  // left is +y
  for (int wheel = 0; wheel < 2; ++wheel)
    wheels[wheel] = MobilizedBody::Pin(body, Transform(kAxleFrame, Vec3(0, side[wheel], 0)), wheel_body,
                                       Transform(kAxleFrame));

  if (options.mount == Mount::floor && options.rolling == RollingModel::no_slip_1d) {
    // Rolling: the wheel point at the contact does not move along the floor.
    for (int wheel = 0; wheel < 2; ++wheel)
      Constraint::NoSlip1D(base, Vec3(0, side[wheel], -R), UnitVec3(XAxis), matter.Ground(), wheels[wheel]);
    // No lateral slip; for both wheels it is one and the same equation.
    Constraint::NoSlip1D(base, Vec3(0, side[0], -R), UnitVec3(YAxis), matter.Ground(), wheels[0]);
  } else if (options.mount == Mount::floor) {
    Constraint::Custom(new RollingContacts(matter, base, body, wheels[0], wheels[1], R, 2 * half_track_m));
  }

  motors = new WheelMotors(*this);
  Force::Custom(forces, motors);  // takes ownership
  if (kind == MotorKind::ideal)
    for (int wheel = 0; wheel < 2; ++wheel) Motion::Custom(wheels[wheel], new PrescribedWheelAcceleration(*this, wheel));
  push_force = Force::DiscreteForces(forces, matter);
  if (options.mount == Mount::floor && options.chassis_contact) Force::Custom(forces, new FloorContact(body, spec));

  system.realizeTopology();
}

State Plant::Model::make_state(const PlantPoint& point, const std::array<WheelCommand, 2>& commands) const {
  State state = system.getDefaultState();
  for (int wheel = 0; wheel < 2; ++wheel) {
    wheels[wheel].setOneQ(state, MobilizerQIndex(0), point.wheel_rad[wheel]);
    wheels[wheel].setOneU(state, MobilizerUIndex(0), point.wheel_rate_rad_s[wheel]);
  }
  if (options.mount == Mount::floor) {
    body.setOneQ(state, MobilizerQIndex(0), point.tilt_rad);
    body.setOneU(state, MobilizerUIndex(0), point.tilt_rate_rad_s);
    // Base velocities from rolling: each wheel's ground speed is R times its
    // absolute spin; the difference turns the robot.
    const double spin_left = point.wheel_rate_rad_s[0] + point.tilt_rate_rad_s;
    const double spin_right = point.wheel_rate_rad_s[1] + point.tilt_rate_rad_s;
    const double speed = wheel_radius_m * 0.5 * (spin_left + spin_right);
    const double yaw_rate = wheel_radius_m * (spin_right - spin_left) / (2 * half_track_m);
    base.setOneU(state, MobilizerUIndex(0), yaw_rate);
    base.setOneU(state, MobilizerUIndex(1), speed);
    base.setOneU(state, MobilizerUIndex(2), 0);
  }
  set_commands(state, commands);
  system.realize(state, Stage::Velocity);
  return state;
}

PlantPoint Plant::Model::point_of(const State& state) const {
  PlantPoint point;
  point.tilt_rad = tilt_rad(state);
  point.tilt_rate_rad_s = tilt_rate_rad_s(state);
  for (int wheel = 0; wheel < 2; ++wheel) {
    point.wheel_rad[wheel] = wheel_angle_rad(state, wheel);
    point.wheel_rate_rad_s[wheel] = wheel_rate_rad_s(state, wheel);
  }
  return point;
}

void Plant::Model::set_commands(State& state, const std::array<WheelCommand, 2>& commands) const {
  for (int wheel = 0; wheel < 2; ++wheel) motors->set_command(state, wheel, commands[wheel]);
}

WheelCommand Plant::Model::command(const State& state, int wheel) const { return motors->command(state, wheel); }

double Plant::Model::commanded_angle_rad(const State& state, int wheel) const {
  const WheelCommand c = command(state, wheel);
  return c.command_angle_rad + c.command_rate_rad_s * (state.getTime() - c.command_t0_s);
}

double Plant::Model::wheel_torque_N_m(const State& state, int wheel) const {
  if (!options.motors_enabled) return 0;
  const double angle = wheel_angle_rad(state, wheel);
  const double speed = wheel_rate_rad_s(state, wheel);
  switch (kind) {
    case MotorKind::stepper:
      return stepper.torque_N_m(angle, commanded_angle_rad(state, wheel), speed, options.friction);
    case MotorKind::dc_motor:
      return dc_motor.torque_N_m(command(state, wheel).duty, speed, options.friction);
    case MotorKind::torque:
      return command(state, wheel).torque_N_m;
    case MotorKind::ideal: {
      system.realize(state, Stage::Acceleration);
      Vector motion_forces;
      matter.findMotionForces(state, motion_forces);
      // Simbody reports the motion's multiplier; the torque it applies is its negative.
      return -motion_forces[wheels[wheel].getFirstUIndex(state)];
    }
  }
  return 0;
}

ImuKinematics Plant::Model::imu_kinematics(const State& state) const {
  system.realize(state, Stage::Acceleration);
  const auto& p = spec.imu.position_m;
  const Vec3 station(p[0], p[1], p[2]);
  const Rotation& R_GB = body.getBodyRotation(state);
  const Vec3 specific_force_G = body.findStationAccelerationInGround(state, station) + Vec3(0, 0, kGravity_m_s2);
  const Vec3 specific_force_B = ~R_GB * specific_force_G;
  const Vec3 rate_B = ~R_GB * body.getBodyAngularVelocity(state);
  ImuKinematics imu;
  for (int i = 0; i < 3; ++i) {
    imu.specific_force_m_s2[i] = specific_force_B[i];
    imu.angular_rate_rad_s[i] = rate_B[i];
  }
  return imu;
}

double Plant::Model::tilt_rad(const State& state) const {
  return options.mount == Mount::floor ? body.getOneQ(state, MobilizerQIndex(0)) : 0.0;
}
double Plant::Model::tilt_rate_rad_s(const State& state) const {
  return options.mount == Mount::floor ? body.getOneU(state, MobilizerUIndex(0)) : 0.0;
}
double Plant::Model::tilt_accel_rad_s2(const State& state) const {
  return options.mount == Mount::floor ? body.getOneUDot(state, MobilizerUIndex(0)) : 0.0;
}
double Plant::Model::wheel_angle_rad(const State& state, int wheel) const {
  return wheels[wheel].getOneQ(state, MobilizerQIndex(0));
}
double Plant::Model::wheel_rate_rad_s(const State& state, int wheel) const {
  return wheels[wheel].getOneU(state, MobilizerUIndex(0));
}
double Plant::Model::wheel_accel_rad_s2(const State& state, int wheel) const {
  return wheels[wheel].getOneUDot(state, MobilizerUIndex(0));
}

// ------------------------------------------------------------------ the plant

PlantOptions pulse_driven(PlantOptions options) {
  options.integrator = PlantIntegrator::runge_kutta_merson;
  return options;
}

Plant::Plant(const RobotSpec& spec, PlantOptions options)
    : model_(std::make_unique<Model>(spec, options, motor_kind(spec, options))) {
  Model& m = *model_;
  if (options.integrator != PlantIntegrator::runge_kutta_merson) {
    if (options.integrator == PlantIntegrator::runge_kutta_3_fixed)
      m.integrator = std::make_unique<RungeKutta3Integrator>(m.system);
    else if (options.integrator == PlantIntegrator::merson_fixed)
      m.integrator = std::make_unique<RungeKuttaMersonIntegrator>(m.system);
    else
      m.integrator = std::make_unique<SemiExplicitEulerIntegrator>(m.system, options.max_step_s);
    m.integrator->setFixedStepSize(options.max_step_s);
    // With the step fixed, an error estimate can only reject and retry the
    // same step: accept every step.
    m.integrator->setAccuracy(0.5);
  } else {
    m.integrator = std::make_unique<RungeKuttaMersonIntegrator>(m.system);
    m.integrator->setAccuracy(options.accuracy);
    m.integrator->setMaximumStepSize(options.max_step_s);
  }
  m.integrator->setConstraintTolerance(1e-9);
  m.integrator->setAllowInterpolation(false);
  reset(PlantPoint{});
}

Plant::~Plant() = default;

void Plant::reset(const PlantPoint& point) {
  Model& m = *model_;
  std::array<WheelCommand, 2> commands{};
  for (int wheel = 0; wheel < 2; ++wheel) {
    if (m.kind == MotorKind::stepper) {
      m.microsteps[wheel] = std::lround(point.wheel_rad[wheel] / m.stepper.microstep_angle_rad);
      commands[wheel].command_angle_rad = m.microsteps[wheel] * m.stepper.microstep_angle_rad;
    } else {
      m.microsteps[wheel] = 0;
    }
    m.step_position[wheel] = static_cast<double>(m.microsteps[wheel]);
  }
  m.pending_push_N_s = 0;
  m.has_fallen = false;
  m.integrator->initialize(m.make_state(point, commands));
}

StepResult Plant::step_to(double time_s, const PlantInputs& inputs) {
  Model& m = *model_;
  Integrator& integ = *m.integrator;
  State& state = integ.updAdvancedState();
  const double t0 = state.getTime();
  const double interval = time_s - t0;
  if (!(interval > 0)) throw std::invalid_argument("Plant::step_to: time must advance");

  std::array<WheelCommand, 2> commands{};
  for (int wheel = 0; wheel < 2; ++wheel) {
    WheelCommand& c = commands[wheel];
    c.command_t0_s = t0;
    if (m.kind == MotorKind::stepper) {
      // The driver counts whole STEP pulses. Pulses at a steady rate are
      // evenly spaced, so the rotor's magnetic equilibrium is taken to sweep
      // linearly through the exact (fractional) position; a held count is a
      // step of the staircase.
      const double after = inputs.microstep_hold ? static_cast<double>((*inputs.microstep_hold)[wheel])
                                                 : m.step_position[wheel] + inputs.step_rate_hz[wheel] * interval;
      const double before = inputs.microstep_hold ? after : m.step_position[wheel];
      m.step_position[wheel] = after;
      m.microsteps[wheel] = static_cast<long>(std::floor(after + 1e-9));
      c.command_angle_rad = before * m.stepper.microstep_angle_rad;
      c.command_rate_rad_s = (after - before) * m.stepper.microstep_angle_rad / interval;
    }
    c.duty = inputs.duty[wheel];
    c.torque_N_m = inputs.wheel_torque_N_m[wheel];
    c.accel_rad_s2 = inputs.wheel_accel_rad_s2[wheel];
  }
  m.set_commands(state, commands);

  const bool pushing = m.pending_push_N_s != 0;
  if (pushing) {
    m.push_force.addForceToBodyPoint(state, m.body, Vec3(0, 0, m.spec.body.com_height_m),
                                     Vec3(m.pending_push_N_s / interval, 0, 0));
    m.pending_push_N_s = 0;
  }

  if (m.options.integrator != PlantIntegrator::runge_kutta_merson) {
    // Whole steps that land exactly on the control instant.
    const double steps = std::ceil(interval / m.options.max_step_s - 1e-9);
    integ.setFixedStepSize(interval / steps);
  }
  integ.reinitialize(Stage::Dynamics, false);
  for (int guard = 0; integ.getTime() < time_s && guard < 1000000; ++guard) integ.stepTo(time_s, time_s);
  if (pushing) {
    m.push_force.clearAllBodyForces(integ.updAdvancedState());
    integ.reinitialize(Stage::Dynamics, false);
  }

  if (std::abs(tilt_rad()) >= m.options.fallen_angle_rad) m.has_fallen = true;
  return StepResult{integ.getTime(), m.has_fallen};
}

void Plant::jump_microsteps_to(const std::array<long, 2>& counts) {
  Model& m = *model_;
  if (m.kind != MotorKind::stepper) return;
  State& state = m.integrator->updAdvancedState();
  std::array<WheelCommand, 2> commands{m.command(state, 0), m.command(state, 1)};
  for (int wheel = 0; wheel < 2; ++wheel) {
    m.step_position[wheel] = static_cast<double>(counts[wheel]);
    m.microsteps[wheel] = counts[wheel];
    commands[wheel].command_angle_rad = counts[wheel] * m.stepper.microstep_angle_rad;
    commands[wheel].command_rate_rad_s = 0;
    commands[wheel].command_t0_s = state.getTime();
  }
  m.set_commands(state, commands);
}

void Plant::push_next_interval(double impulse_N_s) { model_->pending_push_N_s += impulse_N_s; }

double Plant::time_s() const { return model_->integrator->getTime(); }
double Plant::tilt_rad() const { return model_->tilt_rad(model_->integrator->getState()); }
double Plant::tilt_rate_rad_s() const { return model_->tilt_rate_rad_s(model_->integrator->getState()); }
double Plant::wheel_angle_rad(int wheel) const {
  return model_->wheel_angle_rad(model_->integrator->getState(), wheel);
}
double Plant::wheel_rate_rad_s(int wheel) const {
  return model_->wheel_rate_rad_s(model_->integrator->getState(), wheel);
}
double Plant::yaw_rad() const {
  if (model_->options.mount != Mount::floor) return 0;
  return model_->base.getOneQ(model_->integrator->getState(), MobilizerQIndex(0));
}
std::array<double, 2> Plant::floor_position_m() const {
  if (model_->options.mount != Mount::floor) return {0, 0};
  const State& state = model_->integrator->getState();
  return {model_->base.getOneQ(state, MobilizerQIndex(1)), model_->base.getOneQ(state, MobilizerQIndex(2))};
}
long Plant::commanded_microsteps(int wheel) const { return model_->microsteps[wheel]; }
double Plant::commanded_angle_rad(int wheel) const {
  return model_->step_position[wheel] * model_->stepper.microstep_angle_rad;
}
double Plant::actual_microsteps(int wheel) const {
  if (model_->spec.actuator.type != ActuatorType::stepper) return 0;
  return wheel_angle_rad(wheel) / model_->stepper.microstep_angle_rad;
}
long Plant::encoder_counts(int wheel) const {
  const double counts_per_rev = model_->spec.actuator.dc_motor.encoder_counts_per_wheel_rev();
  return static_cast<long>(std::floor(wheel_angle_rad(wheel) * counts_per_rev / (2 * Pi)));
}
double Plant::motor_torque_N_m(int wheel) const {
  const State& state = model_->integrator->getState();
  model_->system.realize(state, Stage::Velocity);
  return model_->wheel_torque_N_m(state, wheel);
}
ImuKinematics Plant::imu_kinematics() const { return model_->imu_kinematics(model_->integrator->getState()); }
bool Plant::fallen() const { return model_->has_fallen; }
double Plant::energy_J() const {
  const State& state = model_->integrator->getState();
  model_->system.realize(state, Stage::Dynamics);
  return model_->system.calcEnergy(state);
}
const RobotSpec& Plant::spec() const { return model_->spec; }
const PlantOptions& Plant::options() const { return model_->options; }
double Plant::microstep_angle_rad() const { return model_->stepper.microstep_angle_rad; }
Plant::Model& Plant::model() { return *model_; }

}  // namespace upright
