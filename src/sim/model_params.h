#pragma once
/// @file
/// Every physical parameter of the Kenken model, in SI units.
///
/// The defaults here are the single source of truth; the model file
/// studies/models/kenken.yaml restates them with the citation of each value
/// (Hyon, Emura & Mita, "Dynamics-based control of a one-legged hopping
/// robot", Proc. IMechE Part I 217 (2003), Table 1, or a documented choice).
/// `loadModelParams()` refuses a file with an unknown key, a missing key, a
/// value of the wrong type or a value outside its valid range, naming the
/// file, the key, the value and the range.

/// The key, SI unit, valid range and meaning of every number of the file are
/// the field records below (common/field.h), one table per struct: the
/// reader, the writer, the range checks and docs/parameters.md use them.

#include <array>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/field.h"

namespace hoptune::sim {

/// Rigid body of the robot: trunk plus the share of the boom it carries.
/// Fields: kBodyFields.
struct BodyParams {
  double mass = 9.66;
  double inertia_about_hip = 0.46;
  double com_x = 0.10;
  double com_z = 0.0;
  double length = 0.85;
  double tail_x = -0.20;
};

/// The records of BodyParams: the file's section `body`.
inline constexpr std::array<common::Field<BodyParams>, 6> kBodyFields{{
    {"mass", "kg", 0, 100, &BodyParams::mass, "Body mass including the boom.",
     common::Ends::kOpenMin},
    {"inertia_about_hip", "kg*m^2", 0, 10, &BodyParams::inertia_about_hip,
     "Pitch inertia of the body about the hip; above body.mass · |com|² (a positive central "
     "inertia).",
     common::Ends::kOpenMin},
    {"com_x", "m", -0.5, 0.5, &BodyParams::com_x, "Centre of mass ahead of the hip along x_B."},
    {"com_z", "m", -0.5, 0.5, &BodyParams::com_z, "Centre of mass above the hip along z_B."},
    {"length", "m", 0, 2, &BodyParams::length, "Body length, nose to tail.",
     common::Ends::kOpenMin},
    {"tail_x", "m", -1, 0, &BodyParams::tail_x, "Rearmost body point along x_B."},
}};

/// One leg link, modelled as a slender rod with its CM on the link axis.
/// Fields: kLinkFields.
struct LinkParams {
  double mass = 1.0;
  double length = 0.18;
  double com_fraction = 0.5;
};

/// The records of LinkParams: the file's sections `thigh`, `shank` and
/// `foot`.
inline constexpr std::array<common::Field<LinkParams>, 3> kLinkFields{{
    {"mass", "kg", 0, 20, &LinkParams::mass, "Mass of the link.", common::Ends::kOpenMin},
    {"length", "m", 0, 1, &LinkParams::length, "Joint-to-joint length of the link.",
     common::Ends::kOpenMin},
    {"com_fraction", "-", 0, 1, &LinkParams::com_fraction,
     "Distance of the link's centre of mass from its proximal joint, over its length."},
}};

/// The leg: three links, the leg spring and the joint stops. Fields:
/// kLinkFields for each link, kLegFields for the rest.
struct LegParams {
  LinkParams thigh{2.42, 0.18, 0.5};
  LinkParams shank{0.75, 0.18, 0.2};
  LinkParams foot{0.43, 0.18, 0.3};
  double spring_stiffness = 20000.0;
  double spring_damping = 0.0;
  double spring_solid_stiffness = 1.0e6;
  double spring_solid_damping = 500.0;
  double spring_lever = 0.06;
  double hip_min = -1.2217;
  double hip_max = 0.5236;
  double knee_min = -2.1049;
  double knee_max = -0.5794;
  double ankle_min = -2.618;
  double ankle_max = -0.0873;
  double stop_stiffness = 2000.0;
  double stop_damping = 10.0;
};

/// The records of LegParams' numbers: the file's section `leg`.
inline constexpr std::array<common::Field<LegParams>, 13> kLegFields{{
    {"spring_stiffness", "N/m", 0, 1e6, &LegParams::spring_stiffness,
     "Stiffness of both leg springs together."},
    {"spring_damping", "N*s/m", 0, 1e4, &LegParams::spring_damping,
     "Damping of the stretched spring."},
    {"spring_solid_stiffness", "N/m", 0, 1e9, &LegParams::spring_solid_stiffness,
     "Stiffness of the closed-coil (solid) spring in compression."},
    {"spring_solid_damping", "N*s/m", 0, 1e5, &LegParams::spring_solid_damping,
     "Damping of the solid spring."},
    {"spring_lever", "m", 0, 0.18, &LegParams::spring_lever,
     "Distance from the knee to the spring's thigh anchor, and from the ankle to the heel.",
     common::Ends::kOpenMin},
    {"hip_min", "rad", -2, 0, &LegParams::hip_min,
     "Hip stop, flexion side (thigh forward); below hip_max."},
    {"hip_max", "rad", 0, 2, &LegParams::hip_max, "Hip stop, extension side (thigh back)."},
    {"knee_min", "rad", -3, 0, &LegParams::knee_min,
     "Knee stop, most flexed (r = 0.31 m); below knee_max."},
    {"knee_max", "rad", -3, 0, &LegParams::knee_max, "Knee stop, most extended (r = 0.52 m)."},
    {"ankle_min", "rad", -3.1, 0, &LegParams::ankle_min, "Ankle stop, lower end; below ankle_max."},
    {"ankle_max", "rad", -3.1, 0, &LegParams::ankle_max, "Ankle stop, upper end."},
    {"stop_stiffness", "N*m/rad", 0, 1e6, &LegParams::stop_stiffness, "Joint stop stiffness."},
    {"stop_damping", "N*m*s/rad", 0, 1e4, &LegParams::stop_damping, "Joint stop damping."},
}};

/// How the toe's tangential (friction) force is modelled.
enum class FrictionModel {
  /// Coulomb's law regularized, F = −μ N v / √(v² + v_s²): no state, but a
  /// stiff damper μN/v_s in stance that caps an explicit step near 60 µs.
  kRegularized,
  /// Elastic stiction: a spring-damper (tangential_stiffness,
  /// tangential_damping) to an anchor that holds a stuck toe and slides once
  /// the spring force reaches μN. One state, the toe's deflection from its
  /// anchor; no stiff term, so steps are set by the rest of the robot.
  kStiction
};

/// Toe–ground contact: Hunt–Crossley normal force and Coulomb friction,
/// regularized or as elastic stiction. Fields: kContactFields.
struct ContactParams {
  FrictionModel friction_model = FrictionModel::kStiction;
  double stiffness = 5.0e6;
  double dissipation = 0.5;
  double friction = 0.8;
  double slip_velocity = 0.02;
  double switch_threshold = 5.0;
  double tangential_stiffness = 2.0e5;
  double tangential_damping = 600.0;
};

/// The records of ContactParams' numbers: the file's section `contact`.
inline constexpr std::array<common::Field<ContactParams>, 7> kContactFields{{
    {"stiffness", "N/m^1.5", 0, 1e9, &ContactParams::stiffness,
     "Hunt–Crossley k in N = k δ^1.5 (1 + 1.5 c δ̇), δ the toe's penetration.",
     common::Ends::kOpenMin},
    {"dissipation", "s/m", 0, 10, &ContactParams::dissipation, "Hunt–Crossley dissipation c."},
    {"friction", "-", 0, 3, &ContactParams::friction, "Coulomb friction coefficient μ."},
    {"slip_velocity", "m/s", 0, 1, &ContactParams::slip_velocity,
     "Regularisation velocity v_s of the regularized friction model.", common::Ends::kOpenMin},
    {"switch_threshold", "N", 0, 200, &ContactParams::switch_threshold,
     "The foot switch closes above this normal force."},
    {"tangential_stiffness", "N/m", 0, 1e8, &ContactParams::tangential_stiffness,
     "Stiction anchor spring; the stuck toe deflects μN/k at most.", common::Ends::kOpenMin},
    {"tangential_damping", "N*s/m", 0, 1e5, &ContactParams::tangential_damping,
     "Stiction anchor damping. Its ratio to the stiffness is also the time constant with which "
     "a sliding anchor follows the toe.",
     common::Ends::kOpenMin},
}};

/// One electro-hydraulic servo-actuator: servovalve + single-ended cylinder.
/// Fields: kHydraulicFields.
struct HydraulicParams {
  double supply_pressure = 14.0e6;
  double tank_pressure = 0.0;
  double vapour_pressure = -0.098e6;
  double relief_pressure = 15.4e6;
  double relief_conductance = 3.5e-10;
  double bulk_modulus = 0.69e9;
  double air_knee_pressure = 0.2e6;
  double rated_current = 0.010;
  double valve_frequency = 250.0;
  double valve_damping = 0.7;
  double rated_flow = 1.99e-4;
  double rated_drop = 7.0e6;
  double flow_regularisation = 1.0e4;
  double bore_diameter = 14.145e-3;
  double rod_diameter = 8.0e-3;
  double stroke = 0.115;
  double dead_volume = 3.0e-6;
  double internal_leakage = 2.0e-13;
  double external_leakage = 0.0;
  double piston_mass = 0.15;
  double coulomb_friction = 40.0;
  double viscous_friction = 100.0;
  double friction_velocity = 0.005;
  double moment_arm = 0.06;
  double stroke_margin = 0.005;

  double capArea() const;  ///< A1 = π D²/4 [m²].
  double rodArea() const;  ///< A2 = A1 − π d²/4 [m²].
  /// K_v of one valve land: Q = K_v u √Δp with u ∈ [−1, 1] [m³/(s·√Pa)].
  double flowGain() const;
};

/// The records of HydraulicParams: the file's section `hydraulics`.
/// Pressures are gauge pressures.
inline constexpr std::array<common::Field<HydraulicParams>, 25> kHydraulicFields{{
    {"supply_pressure", "Pa", 0, 40e6, &HydraulicParams::supply_pressure, "Supply pressure P_s.",
     common::Ends::kOpenMin},
    {"tank_pressure", "Pa", -0.1e6, 5e6, &HydraulicParams::tank_pressure, "Return line pressure."},
    {"vapour_pressure", "Pa", -0.101325e6, 0, &HydraulicParams::vapour_pressure,
     "Cavitation floor; below tank_pressure."},
    {"relief_pressure", "Pa", 0, 50e6, &HydraulicParams::relief_pressure,
     "Cracking pressure of the relief valve; above supply_pressure.", common::Ends::kOpenMin},
    {"relief_conductance", "m^3/(s*Pa)", 0, 1e-6, &HydraulicParams::relief_conductance,
     "Relief flow per Pa above the cracking pressure.", common::Ends::kOpenMin},
    {"bulk_modulus", "Pa", 1e7, 3e9, &HydraulicParams::bulk_modulus,
     "Effective bulk modulus β_e of the oil.", common::Ends::kOpenMin},
    {"air_knee_pressure", "Pa", 0, 5e6, &HydraulicParams::air_knee_pressure,
     "Pressure scale of the loss of stiffness at low pressure (entrained air).",
     common::Ends::kOpenMin},
    {"rated_current", "A", 0, 1, &HydraulicParams::rated_current, "Servovalve rated current.",
     common::Ends::kOpenMin},
    {"valve_frequency", "Hz", 1, 5000, &HydraulicParams::valve_frequency,
     "Servovalve natural frequency ω_n/2π.", common::Ends::kOpenMin},
    {"valve_damping", "-", 0, 5, &HydraulicParams::valve_damping, "Servovalve damping ratio ζ.",
     common::Ends::kOpenMin},
    {"rated_flow", "m^3/s", 0, 1e-2, &HydraulicParams::rated_flow,
     "Valve flow at rated current and the rated drop.", common::Ends::kOpenMin},
    {"rated_drop", "Pa", 0, 40e6, &HydraulicParams::rated_drop,
     "Total valve pressure drop (both lands) of the rated flow.", common::Ends::kOpenMin},
    {"flow_regularisation", "Pa", 0, 1e6, &HydraulicParams::flow_regularisation,
     "Pressure drop below which the valve's √Δp is linearized.", common::Ends::kOpenMin},
    {"bore_diameter", "m", 0, 0.2, &HydraulicParams::bore_diameter, "Cylinder bore D.",
     common::Ends::kOpenMin},
    {"rod_diameter", "m", 0, 0.2, &HydraulicParams::rod_diameter,
     "Piston rod diameter d; below bore_diameter.", common::Ends::kOpenMax},
    {"stroke", "m", 0, 1, &HydraulicParams::stroke,
     "Piston stroke; at least moment_arm × the hip's and the knee's joint range + "
     "2 stroke_margin.",
     common::Ends::kOpenMin},
    {"dead_volume", "m^3", 0, 1e-3, &HydraulicParams::dead_volume,
     "Oil volume of each chamber at the end of the stroke.", common::Ends::kOpenMin},
    {"internal_leakage", "m^3/(s*Pa)", 0, 1e-9, &HydraulicParams::internal_leakage,
     "Internal (cross-piston) leakage coefficient C_ip."},
    {"external_leakage", "m^3/(s*Pa)", 0, 1e-9, &HydraulicParams::external_leakage,
     "External leakage coefficient C_ep."},
    {"piston_mass", "kg", 0, 10, &HydraulicParams::piston_mass,
     "Moving mass m_c: piston, rod and oil."},
    {"coulomb_friction", "N", 0, 1000, &HydraulicParams::coulomb_friction,
     "Coulomb friction of the seals."},
    {"viscous_friction", "N*s/m", 0, 1e5, &HydraulicParams::viscous_friction,
     "Viscous friction of the piston."},
    {"friction_velocity", "m/s", 0, 1, &HydraulicParams::friction_velocity,
     "Regularisation velocity of the seals' Coulomb friction.", common::Ends::kOpenMin},
    {"moment_arm", "m", 0, 0.5, &HydraulicParams::moment_arm,
     "Constant moment arm of the cylinder on its joint.", common::Ends::kOpenMin},
    {"stroke_margin", "m", 0, 0.1, &HydraulicParams::stroke_margin,
     "Piston travel left at each joint stop."},
}};

/// Which integration scheme advances a run (docs/simulation.md).
enum class IntegratorScheme {
  /// Simbody's error-controlled Runge–Kutta–Merson with its event handling:
  /// the reference.
  kRkm,
  /// The project's own embedded Runge–Kutta (Kutta–Merson 4(3), or
  /// Dormand–Prince 5(4) below accuracy 2e-6) that steps from controller
  /// sample to controller sample, keeps its step size across the
  /// zero-order-hold change and localizes the flight apex on its dense
  /// output (sim/sampled_integrator.h).
  kSampled
};

/// Integrator and sampling settings of a simulation. Fields:
/// kSimulationFields.
struct SimulationParams {
  IntegratorScheme integrator = IntegratorScheme::kSampled;
  double gravity = 9.80665;
  double accuracy = 1.0e-4;
  double control_period = 0.0005;
  double output_interval = 0.001;
  double fall_hip_height = 0.12;
  double fall_pitch = 1.0472;
};

/// The records of SimulationParams' numbers: the file's section
/// `simulation`.
inline constexpr std::array<common::Field<SimulationParams>, 6> kSimulationFields{{
    {"gravity", "m/s^2", 0, 30, &SimulationParams::gravity, "Gravitational acceleration."},
    {"accuracy", "-", 1e-12, 1e-1, &SimulationParams::accuracy,
     "Relative accuracy of the integrator."},
    {"control_period", "s", 1e-4, 0.01, &SimulationParams::control_period,
     "Controller sample period; the command is held (zero-order hold) in between. Kenken's "
     "timer runs at 0.5 ms (paper sec. 2.2). The range is ours: every sample restarts the "
     "integrator (20–70 µs each, shared/DEPENDENCIES.md), so a period far below 0.1 ms makes a "
     "run take hours (1 ns never ends in practice); above 10 ms the hold is slower than the "
     "hop's stance phase can be controlled."},
    {"output_interval", "s", 1e-5, 10, &SimulationParams::output_interval,
     "Sample interval of the time series. The range is ours: at most 10^5 samples per "
     "simulated second (below it the output, not the physics, sets the cost, and 1e-300 s "
     "never ends), at least one sample every 10 s."},
    {"fall_hip_height", "m", 0, 1, &SimulationParams::fall_hip_height,
     "The run ends as a fall when the hip is lower."},
    {"fall_pitch", "rad", 0, 3.2, &SimulationParams::fall_pitch,
     "The run ends as a fall when |φ| is larger.", common::Ends::kOpenMin},
}};

/// The whole model.
struct ModelParams {
  BodyParams body;
  LegParams leg;
  ContactParams contact;
  HydraulicParams hydraulics;  ///< Shared by the hip and knee actuators.
  SimulationParams simulation;
};

/// Calls `f(section, fields, part)` for each section of the model file that
/// holds numbers, in file order: `section` its name ("body", "thigh", ...),
/// `fields` its table of records above and `part` the struct of `model` it
/// fills, const when `model` is. The two named choices of the file
/// (contact.friction_model, simulation.integrator) are not numbers and have
/// no records.
template <class Model, class F>
void forEachModelSection(Model& model, F&& f) {
  static_assert(std::is_same_v<std::remove_const_t<Model>, ModelParams>,
                "forEachModelSection visits a ModelParams");
  f("body", kBodyFields, model.body);
  f("thigh", kLinkFields, model.leg.thigh);
  f("shank", kLinkFields, model.leg.shank);
  f("foot", kLinkFields, model.leg.foot);
  f("leg", kLegFields, model.leg);
  f("contact", kContactFields, model.contact);
  f("hydraulics", kHydraulicFields, model.hydraulics);
  f("simulation", kSimulationFields, model.simulation);
}

/// Raised for an unreadable or invalid model file.
class ModelParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and validates a model file. Throws ModelParamError.
ModelParams loadModelParams(const std::string& path);
/// Parses a model from YAML text; `origin` names it in error messages.
ModelParams parseModelParams(const std::string& yaml_text, const std::string& origin);
/// Writes every field, so that loadModelParams() reads back the same values.
std::string toYaml(const ModelParams& params);
/// Range checks of every field and the cross-field rules. Throws ModelParamError.
void validate(const ModelParams& params, const std::string& origin = "<model>");
/// The model file's name of a choice ("regularized", "stiction", "rkm",
/// "sampled").
const char* toString(FrictionModel m);
const char* toString(IntegratorScheme s);

/// A stable hash (FNV-1a, hex) of the canonical YAML of the parameters.
std::string modelHash(const ModelParams& params);

/// The names "section.key" of every field, in file order (e.g.
/// "hydraulics.bulk_modulus"): what a study may perturb.
std::vector<std::string> modelFieldNames();
/// The field named "section.key" of `params`, or nullptr if there is none.
double* findModelField(ModelParams& params, const std::string& name);

/// The reference of every key of the model file in file order
/// (docs/parameters.md): "section.key", unit, valid range (the names of a
/// choice), default and meaning, numbers written as in the file.
std::vector<common::ReferenceRow> modelParamsReference();

}  // namespace hoptune::sim
