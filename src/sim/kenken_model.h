#pragma once
/// @file
/// The planar Simbody model of Kenken (Hyon, Emura & Mita 2003, section 2
/// and Table 1): a pitching, translating body; a three-link leg (thigh,
/// shank, foot) with actuated hip and knee and a passive ankle; the leg
/// spring from thigh to heel parallel to the shank; joint stops; a compliant
/// toe contact; and one hydraulic servo-actuator per actuated joint.
///
/// Coordinates and signs follow docs/conventions.md. The hip (q1) and ankle
/// (q3) pins are built about −Z so that their q's match the paper's
/// equations; see that file.
///
/// A KenkenModel owns its SimTK::MultibodySystem and is neither copyable nor
/// movable (Simbody handles point into it). Build one per thread.

#include <Simbody.h>

#include <memory>
#include <optional>
#include <string>

#include "common/yaml_reader.h"
#include "controller/controller_io.h"
#include "sim/hydraulic_force.h"
#include "sim/leg_spring.h"
#include "sim/model_params.h"
#include "sim/toe_contact.h"

namespace hoptune::sim {

struct ControllerSnapshot;  // sim/controller_state_json.h

class ApexWatcher;
class ControlSampler;
class InputSource;
class PushForce;
class PushSampler;

/// Generalized coordinates in the paper's notation.
struct Configuration {
  double x = 0, z = 0, phi = 0;  ///< Hip position in W and body pitch [m, m, rad].
  double q1 = 0, q2 = 0, q3 = 0;  ///< Hip, knee, ankle [rad].
};

/// Generalized speeds in the paper's notation.
struct Velocity {
  double xd = 0, zd = 0, phid = 0;
  double q1d = 0, q2d = 0, q3d = 0;
};

/// Energy bookkeeping of the multibody system [J].
struct EnergyTerms {
  double kinetic = 0;
  double potential = 0;  ///< Gravity, leg spring, joint stops and contact.
  double mechanical() const { return kinetic + potential; }
};

/// Everything recorded at one output instant.
struct Sample {
  double t = 0;
  Configuration q;
  Velocity u;
  double r = 0, theta = 0;              ///< Virtual leg from the actual q3 [m, rad].
  double r_ideal = 0, theta_ideal = 0;  ///< Virtual leg if q3 = q2 (paper's "dummy").
  double cm_x = 0, cm_z = 0;            ///< System centre of mass [m].
  double toe_x = 0, toe_z = 0;
  bool foot_switch = false;
  double grf_x = 0, grf_z = 0;          ///< Ground reaction force on the toe [N].
  double spring_force = 0;              ///< Leg spring tension, negative when solid [N].
  ActuatorOutput hip, knee;
  double hip_current = 0, knee_current = 0;  ///< Held valve currents [A].
  double hip_supply_energy = 0, knee_supply_energy = 0;  ///< [J]
  double hip_work = 0, knee_work = 0;   ///< ∫ F ẋ dt [J]
  EnergyTerms energy;
  int phase = -1;                       ///< Controller phase, −1 for open loop.
};

/// The points a drawing of the robot needs, in W as (x, z) [m]: the body's
/// ends, the three joints, the toe, and the leg spring's ends.
struct LinkPoints {
  SimTK::Vec2 p_WTail, p_WNose;  ///< Body ends (body.tail_x and tail_x + length along x_B).
  SimTK::Vec2 p_WH, p_WK, p_WA;  ///< Hip, knee and ankle joints.
  SimTK::Vec2 p_WT;              ///< Toe (the contact point).
  SimTK::Vec2 p_WHeel, p_WS;     ///< The spring's heel end on the foot and anchor on the thigh.
};

/// Initial condition of a run.
struct InitialCondition {
  enum class Kind { kDrop, kStanding, kFile };
  Kind kind = Kind::kDrop;
  double drop_height = 0.1;   ///< Toe height above ground for kDrop [m] (paper: 0.1 m).
  double leg_length = 0.45;   ///< Virtual leg length of the nominal pose [m].
  double forward_speed = 0.0;  ///< Initial horizontal speed [m/s].
  std::string state_file;     ///< JSON state for kFile.
};

class KenkenModel {
 public:
  explicit KenkenModel(const ModelParams& params);
  KenkenModel(const KenkenModel&) = delete;
  KenkenModel& operator=(const KenkenModel&) = delete;
  ~KenkenModel();

  const ModelParams& params() const { return params_; }
  SimTK::MultibodySystem& multibodySystem() { return system_; }
  const SimTK::MultibodySystem& multibodySystem() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const HydraulicForce& hip() const { return *hip_; }
  const HydraulicForce& knee() const { return *knee_; }
  const ToeContact& contact() const { return *contact_; }
  const SimTK::MobilizedBody& body() const { return body_; }
  const SimTK::MobilizedBody& foot() const { return foot_; }

  /// The sampled-controller adapter (period = simulation.control_period).
  ControlSampler& sampler() { return *sampler_; }
  const ControlSampler& sampler() const { return *sampler_; }
  /// The flight-apex section (Poincaré section and precise apex times).
  const ApexWatcher& apex() const { return *apex_; }
  /// The push on the body's centre of mass (zero unless a run's push is
  /// on) and its sample clock (sim/disturbance.h).
  const PushForce& push() const { return *push_; }
  const PushSampler& pushSampler() const { return *push_sampler_; }

  /// A realized default state (Topology done, hydraulics at rest).
  SimTK::State defaultState() const;
  Configuration configuration(const SimTK::State& s) const;
  Velocity velocity(const SimTK::State& s) const;
  void setConfiguration(SimTK::State& s, const Configuration& c) const;
  void setVelocity(SimTK::State& s, const Velocity& v) const;

  /// Builds the initial state of a run. Throws std::runtime_error for an
  /// unreadable state file.
  SimTK::State initialState(const InitialCondition& ic) const;
  /// Nominal pose (paper section 4.1): level body, ideal linkage of length
  /// `leg_length`, toe under the system centre of mass; toe at `toe_height`.
  Configuration nominalPose(double leg_length, double toe_height) const;

  /// What the robot's sensors would read (needs Stage::Velocity: the foot
  /// switch is a threshold on the contact force).
  controller::SensorReading readSensors(const SimTK::State& s) const;
  /// Writes both valve currents; they are held until the next write.
  void applyCommand(SimTK::State& s, const controller::CurrentCommand& cmd) const;

  /// Full output row (needs Stage::Acceleration for the flows; realizes it).
  Sample sample(const SimTK::State& s) const;
  /// Only what HopDetector reads (time, configuration, foot switch, supply
  /// energies), computed exactly as sample() does; the rest is left at its
  /// defaults. For runs that keep no time series: the full row costs about
  /// as much as a dynamics evaluation at every output.
  Sample hopSample(const SimTK::State& s) const;
  EnergyTerms energy(const SimTK::State& s) const;
  /// Why the robot counts as fallen, or nothing. Needs Stage::Position.
  std::optional<std::string> fallReason(const SimTK::State& s) const;

  /// Total mass of the robot [kg].
  double totalMass() const;

  /// The drawing points of the robot (needs Stage::Position).
  LinkPoints linkPoints(const SimTK::State& s) const;
  /// The same for a configuration, through a scratch state of this model.
  LinkPoints linkPoints(const Configuration& q) const;

  /// Toe position in the body frame B, (x_B, z_B) [m].
  SimTK::Vec2 toeInBody(const SimTK::State& s) const;

 private:
  ModelParams params_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody body_, thigh_, shank_, foot_;
  const HydraulicForce* hip_ = nullptr;   // owned by forces_
  const HydraulicForce* knee_ = nullptr;  // owned by forces_
  const ToeContact* contact_ = nullptr;   // owned by forces_
  const LegSpring* spring_ = nullptr;     // owned by forces_
  ControlSampler* sampler_ = nullptr;     // owned by system_
  ApexWatcher* apex_ = nullptr;           // owned by system_
  const PushForce* push_ = nullptr;       // owned by forces_
  PushSampler* push_sampler_ = nullptr;   // owned by system_
  SimTK::Vec3 p_FT_, p_FH_, p_TA_;        // toe, heel on foot; spring anchor on thigh
};

/// Writes the state with named entries as JSON: q, u, each actuator's
/// spool, spool rate, chamber states and held current. The two energy
/// integrals of each actuator are bookkeeping, not dynamics, and restart at
/// zero when the file is loaded. With `controller`, the file also carries
/// the FSM controller's memory and sample-clock time
/// (sim/controller_state_json.h), so a run can continue the same stride.
void saveStateJson(const KenkenModel& model, const SimTK::State& s, const std::string& path,
                   const ControllerSnapshot* controller = nullptr);
/// A state file that cannot be used: what() names the file, the key, the
/// value and the plausible range.
class StateFileError : public common::InputError {
 public:
  using common::InputError::InputError;
};

/// Checks a state file written by saveStateJson() without loading it:
/// `format` "hoptune-state-1", every group (q, u, hip, knee; toe optional)
/// an object of numbers, and each value plausible for this model: joint
/// angles within their stops ± 0.2 rad, pitch within ±π, hip height in
/// [−0.1, 10] m, |x| ≤ 1e3 m, |ẋ|, |ż| ≤ 20 m/s, joint and pitch rates
/// within ±200 rad/s, spool within ±2, chamber states within those of the
/// vapour and relief pressures ± 0.5, currents within ±0.1 A, toe
/// deflection within ±0.1 m, |t| ≤ 1e6 s. Throws StateFileError.
void checkStateFile(const KenkenModel& model, const std::string& path);

/// Reads a state written by saveStateJson(), after checkStateFile().
/// Throws StateFileError.
void loadStateJson(const KenkenModel& model, SimTK::State& s, const std::string& path);

}  // namespace hoptune::sim
