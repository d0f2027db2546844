#pragma once
/// @file
/// Disturbances of a run (issue 17, item 2): a push on the body and a step
/// in the ground height.
///
/// A push is an impulse J = (J_x, J_z) [N·s] on the main body, applied at
/// the body's centre of mass as a rectangular force pulse F = J/τ held over
/// whole controller samples. It starts at a controller sample (every
/// simulation.control_period, 0.5 ms on Kenken), at the first sample at or
/// after a stated time or at the sample where a stated gait phase is
/// detected, and lasts round(τ/Δ) ≥ 1 samples of period Δ, so F is J over
/// that whole number of samples and the impulse delivered is J. The
/// integrators step from sample to sample (sim/sampled_integrator.h) or stop
/// at every sample (Simbody's TimeStepper), so the pulse switches exactly at
/// step boundaries.
///
/// The phases are detected at the controller samples from the foot switch
/// (the robot's own contact sensor), the system centre of mass's vertical
/// velocity ż_c and the localized flight apexes (sim/apex_watcher.h):
///  - `apex`: a flight apex of the hip (ż falls through zero in flight) was
///    localized since the last sample;
///  - `touchdown`: the foot switch closes in a flight (dated at that sample);
///  - `lift_off`: the foot switch has stayed open for kPhaseDebounce (dated
///    then, kPhaseDebounce after the toe left; a bounce that reopens the
///    switch for a few ms after an impact is no lift-off);
///  - `mid_flight`: in flight, ż_c falls through zero: the top of the centre
///    of mass's ballistic arc, the middle of a flight that lands at the
///    height it left (a drop, which starts at that top, has none);
///  - `mid_stance`: in stance, ż_c rises through zero: the bottom of the
///    centre of mass's path, the most compressed instant of a spring-mass
///    stance.
/// A phase push starts at the n-th occurrence detected at or after
/// its `after` time.
///
/// A ground step raises the floor by dz [m] (negative: lowers it) for every
/// x at or beyond its `x` [m]: a curb. Steps add up (stairs). Only the toe
/// contact and the body's fall test see the ground; the step's vertical face
/// is not modelled, so a toe that crosses the edge below the new height is
/// pushed up by the contact's penalty force.
///
/// Every disturbance is written as text in one grammar, `key=value` pairs
/// separated by commas, which `hoptune simulate --push/--ground-step` reads
/// and labels and summaries print; scenario and study files give the same
/// keys as a YAML map. All values SI.

#include <Simbody.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "common/field.h"
#include "common/yaml_reader.h"

namespace hoptune::sim {

class KenkenModel;

/// A disturbance that cannot be used: what() names its origin (a flag or a
/// file), the field, the value and the valid range.
class DisturbanceError : public common::InputError {
 public:
  using common::InputError::InputError;
};

/// What starts a push.
enum class PushTrigger { kTime, kApex, kMidFlight, kTouchdown, kMidStance, kLiftOff };
/// "time", "apex", "mid_flight", "touchdown", "mid_stance", "lift_off".
const char* toString(PushTrigger t);

/// A foot-switch opening shorter than this is a bounce, not a lift-off [s]
/// (the hop detector's debounce, sim/hop_detector.h).
inline constexpr double kPhaseDebounce = 0.01;

/// An impulse on the body (see the file comment).
struct Push {
  PushTrigger trigger = PushTrigger::kTime;
  double t = 0;            ///< kTime: the pulse starts at the first sample at or after t [s].
  double after = 0;        ///< Phase triggers: occurrences count from this time on [s].
  int occurrence = 1;      ///< Phase triggers: the n-th occurrence starts it, n ≥ 1.
  double jx = 0;           ///< Horizontal impulse, + forward (x_W) [N·s].
  double jz = 0;           ///< Vertical impulse, + up [N·s].
  double duration = 0.01;  ///< Pulse length τ, rounded to whole samples [s].
};

/// The standard push of docs/studies.md: 2.5 N·s forward in mid-flight, the
/// first after 8 s, over 10 ms. On Kenken's 13.26 kg (Table 1) it changes
/// the centre of mass's forward speed by 0.19 m/s, a fifth of the robot's
/// forward momentum at 1 m/s (13.3 N·s), like the ±0.1–0.3 m/s offsets of
/// issue 17; 8 s leaves a gait started by a drop time to settle.
Push standardPush();

/// A step of the ground height (see the file comment).
struct GroundStep {
  double x = 0;   ///< The edge: the step begins here [m].
  double dz = 0;  ///< Height change for x ≥ `x`, + up [m].
};

/// The ground height at `x` under `steps` [m] (0 without steps).
double groundHeight(const std::vector<GroundStep>& steps, double x);

/// One disturbance of a run.
struct Disturbance {
  enum class Kind { kPush, kGroundStep };
  Kind kind = Kind::kPush;
  Push push;               ///< For kPush.
  GroundStep ground_step;  ///< For kGroundStep.
};

/// The number fields of a push and of a ground step, with their units and
/// valid ranges (common/field.h); `n` (a whole number in [1, 1000]) and
/// `phase` are read beside them.
extern const std::array<common::Field<Push>, 5> kPushFields;
extern const std::array<common::Field<GroundStep>, 2> kGroundStepFields;
/// The valid `phase` names, in PushTrigger order without "time".
const std::vector<std::string>& pushPhaseNames();

/// The push of `text`, "key=value,..." with the keys t (or phase, after,
/// n), jx, jz and duration; a leading item `standard` starts from
/// standardPush() (so "standard,jx=-2.5" pushes backward). `origin` (the
/// flag, e.g. "--push") opens every message. Throws DisturbanceError.
Push parsePush(const std::string& text, const std::string& origin);
/// The ground step of `text`, "x=2.0,dz=0.02" (both required).
GroundStep parseGroundStep(const std::string& text, const std::string& origin);

/// The push in the map `m` of a scenario or study file, starting from
/// `defaults` (keys as in parsePush; `standard: true` starts from
/// standardPush()). Throws common::InputError naming the file and key.
Push readPush(common::YamlMap& m, const Push& defaults = {});
/// The ground step in the map `m` (keys x and dz, both required).
GroundStep readGroundStep(common::YamlMap& m);
/// A `disturbances` list of a scenario or study file: entries
/// `{push: {...}}` or `{ground_step: {...}}`; `key` is the list's key path.
std::vector<Disturbance> readDisturbances(common::YamlMap& parent, const std::string& key);

/// The text of a push or ground step in the grammar of parsePush (every
/// field, shortest round-trip numbers), prefixed "push:" or "ground_step:"
/// for a Disturbance. Parsing the part after the prefix gives it back.
std::string pushText(const Push& p);
std::string groundStepText(const GroundStep& g);
std::string disturbanceText(const Disturbance& d);
/// The same as one YAML flow map, `{push: {t: 3, ...}}`, for study.yaml;
/// pushYamlFields() is the inner map's entries, "t: 3, jx: 2.5, ...".
std::string disturbanceYaml(const Disturbance& d);
std::string pushYamlFields(const Push& p);

/// Checks ranges and consistency (an impulse that is not zero; a whole
/// number of samples at most 0.2 s long), naming `origin`. Throws
/// DisturbanceError.
void validate(const Push& p, const std::string& origin);

/// What a run did with one disturbance, for its summary.
struct AppliedDisturbance {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Disturbance disturbance;
  std::string text;          ///< disturbanceText().
  bool applied = false;      ///< A push started (a ground step is always applied).
  double start = kNaN;       ///< Sample at which the pulse started [s].
  double end = kNaN;         ///< Sample at which it stopped (or the run's end) [s].
  int samples = 0;           ///< Controller samples it was held for.
  double force_x = 0, force_z = 0;  ///< Held force [N].
  double jx = 0, jz = 0;     ///< Delivered impulse ∫F dt [N·s].
};

/// What the phase detector reads at one controller sample.
struct PhaseReading {
  double t = 0;             ///< [s]
  bool foot_switch = false;
  double cm_vz = 0;         ///< Vertical velocity of the system centre of mass [m/s].
  int apexes = 0;           ///< Flight apexes localized so far.
};

/// The gait phases that occurred at one sample (see the file comment).
struct PhaseEvents {
  bool apex = false, touchdown = false, lift_off = false, mid_flight = false, mid_stance = false;
  bool has(PushTrigger t) const;
};

/// Detects the phases sample by sample (pure, no Simbody).
class PhaseDetector {
 public:
  PhaseEvents update(const PhaseReading& r);

 private:
  bool first_ = true;
  bool raw_ = false;           // foot switch at the last sample
  double changed_at_ = -std::numeric_limits<double>::infinity();  // its last change [s]
  bool stance_ = false;        // the accepted contact state
  bool mid_done_ = false;      // this flight's or stance's middle was seen
  bool armed_ = false;         // ż_c had the sign the middle crosses from
  int apexes_ = 0;
};

/// Schedules the pushes of a run sample by sample (pure, no Simbody): the
/// force to hold until the next sample, and the record of each push.
class PushScheduler {
 public:
  PushScheduler() = default;
  /// `period`: the controller sample period [s].
  PushScheduler(const std::vector<Disturbance>& disturbances, double period);

  /// At a sample: the total force (F_x, F_z) [N] to hold until the next one.
  SimTK::Vec2 update(const PhaseReading& r);
  /// Closes a pulse still on at the run's end `t` [s].
  void finish(double t);
  /// Whether a push is still waiting or on.
  bool pending() const;
  const std::vector<AppliedDisturbance>& records() const { return records_; }

 private:
  struct Slot {
    std::size_t record = 0;  // index into records_
    int seen = 0;            // occurrences counted
    int samples = 0;         // pulse length in samples
    enum class State { kWaiting, kOn, kDone } state = State::kWaiting;
  };
  bool triggered(Slot& slot, const PhaseEvents& ev, double t);
  double period_ = 0;
  PhaseDetector phases_;
  std::vector<Slot> slots_;
  std::vector<AppliedDisturbance> records_;
};

/// The push as a Simbody force: a held (F_x, F_z) at the body's centre of
/// mass, a discrete variable written at the controller samples (like the
/// valve currents, sim/hydraulic_force.h). Zero unless a push is on.
class PushForce : public SimTK::Force::Custom::Implementation {
 public:
  PushForce(const SimTK::GeneralForceSubsystem& forces, const SimTK::MobilizedBody& body);
  void realizeTopology(SimTK::State& state) const override;
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  SimTK::Vec2 force(const SimTK::State& state) const;
  void setForce(SimTK::State& state, const SimTK::Vec2& f) const;

 private:
  SimTK::SubsystemIndex subsystem_;
  mutable SimTK::DiscreteVariableIndex index_;  // allocated in realizeTopology()
  SimTK::MobilizedBody body_;
};

/// The pushes' sample clock: at each controller sample it reads the phase
/// (foot switch, ż_c, apexes) from the state and writes the push force.
/// Runs with the sampled integrator call sampleNow() from their sample
/// handler; with Simbody's TimeStepper it is a scheduled event at the
/// controller's sample times, and asks for no events while no push is
/// pending, so that a run without pushes is the run it always was.
class PushSampler : public SimTK::ScheduledEventHandler {
 public:
  PushSampler(const KenkenModel& model, double period);

  /// A fresh run with `disturbances` (their pushes; the rest is ignored).
  void reset(const std::vector<Disturbance>& disturbances) const;
  /// One sample at the state's time unless one was taken then.
  void sampleNow(SimTK::State& state) const;
  /// Record that a sample was taken at `t` (a run restarted between samples).
  void markSampled(double t) const { last_sample_time_ = t; }
  /// Closes the records at the run's end time `t`.
  void finish(double t) const { scheduler_.finish(t); }
  const std::vector<AppliedDisturbance>& records() const { return scheduler_.records(); }

  SimTK::Real getNextEventTime(const SimTK::State& state, bool include_current) const override;
  void handleEvent(SimTK::State& state, SimTK::Real accuracy,
                   bool& should_terminate) const override;

 private:
  const KenkenModel& model_;
  double period_;
  // The sampler belongs to one System, which belongs to one thread.
  mutable PushScheduler scheduler_;
  mutable double last_sample_time_ = -std::numeric_limits<double>::infinity();
};

}  // namespace hoptune::sim
