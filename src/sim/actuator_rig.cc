#include "sim/actuator_rig.h"

#include <Simbody.h>

#include <cmath>
#include <sstream>

#include "sim/hydraulic_force.h"

namespace hoptune::sim {
namespace {

/// Samples the rig every period and writes the held valve current.
class RigSampler : public SimTK::PeriodicEventHandler {
 public:
  RigSampler(const HydraulicForce& actuator, const SimTK::MobilizedBody& slider,
             const OpenLoopSchedule& schedule, const RigOptions& options, double x0)
      : SimTK::PeriodicEventHandler(options.sample_period),
        actuator_(actuator), slider_(slider), schedule_(schedule), options_(options), x0_(x0) {}

  double reference(double t) const {
    return x0_ + options_.ref_amplitude * std::sin(2.0 * M_PI * options_.ref_frequency * t);
  }

  void sample(SimTK::State& s) const {
    double i;
    if (options_.servo_gain > 0) {
      i = options_.servo_gain * (reference(s.getTime()) - actuator_.pistonMotion(s).x);
      const double lim = actuator_.params().rated_current;
      i = std::max(-lim, std::min(lim, i));
    } else {
      i = schedule_.at(s.getTime()).i1;
    }
    actuator_.setCurrent(s, i);
  }

  void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { sample(s); }

 private:
  const HydraulicForce& actuator_;
  const SimTK::MobilizedBody& slider_;
  const OpenLoopSchedule& schedule_;
  const RigOptions& options_;
  double x0_;
};

}  // namespace

RigResult runActuatorRig(const HydraulicParams& hp, const OpenLoopSchedule& schedule,
                         const RigOptions& options) {
  RigResult result;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  // The slider's q is the piston extension x itself (gain 1, no margin); the
  // piston mass moves with the load.
  const double mass = options.load_mass + hp.piston_mass;
  SimTK::MobilizedBody::Slider slider(matter.Ground(), SimTK::Transform(),
                                      SimTK::Body::Rigid(SimTK::MassProperties(
                                          mass, SimTK::Vec3(0), SimTK::Inertia(1e-3))),
                                      SimTK::Transform());
  auto* actuator = new HydraulicForce(forces, slider, hp, ActuatorLinkage{1.0, 0.0, 0.0});
  SimTK::Force::Custom(forces, actuator);
  const double x0 = options.x0 > 0 ? options.x0 : 0.5 * hp.stroke;
  if (options.load_stiffness > 0)
    SimTK::Force::MobilityLinearSpring(forces, slider, SimTK::MobilizerQIndex(0),
                                       options.load_stiffness, x0);
  if (options.load_force != 0)
    SimTK::Force::MobilityConstantForce(forces, slider, SimTK::MobilizerUIndex(0),
                                        -options.load_force);
  // End-of-stroke stops of the cylinder.
  SimTK::Force::MobilityLinearStop(forces, slider, SimTK::MobilizerQIndex(0), 1e7, 1e3, 0.0,
                                   hp.stroke);
  auto* sampler = new RigSampler(*actuator, slider, schedule, options, x0);
  system.addEventHandler(sampler);
  system.realizeTopology();

  SimTK::State state = system.getDefaultState();
  slider.setOneQ(state, 0, x0);
  if (options.blocked) slider.lock(state, SimTK::Motion::Velocity);
  actuator->setActuatorState(state, restState(hp, options.load_force));
  sampler->sample(state);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(options.accuracy);
  SimTK::TimeStepper stepper(system, integ);
  try {
    stepper.initialize(state);
    long k = 0;
    while (true) {
      const SimTK::State& s = stepper.getState();
      system.realize(s, SimTK::Stage::Acceleration);
      RigSample r;
      r.t = s.getTime();
      r.out = actuator->evaluate(s);
      r.x = slider.getOneQ(s, 0);
      r.xdot = slider.getOneU(s, 0);
      r.xddot = slider.getOneUDot(s, 0);
      r.x_ref = options.servo_gain > 0 ? sampler->reference(r.t) : NAN;
      r.current = actuator->current(s);
      result.samples.push_back(r);
      if (s.getTime() >= options.duration - 1e-12) break;
      stepper.stepTo(std::min(options.duration, (++k) * options.output_interval));
    }
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  result.steps = integ.getNumStepsTaken();
  return result;
}

std::string rigCsv(const std::vector<RigSample>& samples) {
  std::ostringstream os;
  os.precision(10);
  os << "t,x,xdot,xddot,x_ref,current,opening,P1,P2,Q1,Q2,Q_supply,force,pressure_force,"
        "friction\n";
  for (const auto& r : samples)
    os << r.t << ',' << r.x << ',' << r.xdot << ',' << r.xddot << ',' << r.x_ref << ','
       << r.current << ',' << r.out.opening << ',' << r.out.P1 << ',' << r.out.P2 << ','
       << r.out.Q1 << ',' << r.out.Q2 << ',' << r.out.Q_supply << ',' << r.out.force << ','
       << r.out.pressure_force << ',' << r.out.friction << '\n';
  return os.str();
}

}  // namespace hoptune::sim
