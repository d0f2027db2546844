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

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hoptune::sim {

/// Rigid body of the robot: trunk plus the share of the boom it carries.
struct BodyParams {
  double mass = 9.66;             ///< Body mass incl. boom [kg], (0, 100].
  double inertia_about_hip = 0.46;  ///< Pitch inertia about the hip [kg·m²], (0, 10].
  double com_x = 0.10;            ///< CM ahead of the hip along x_B [m], [-0.5, 0.5].
  double com_z = 0.0;             ///< CM above the hip along z_B [m], [-0.5, 0.5].
  double length = 0.85;           ///< Body length, nose to tail [m], (0, 2].
  double tail_x = -0.20;          ///< Rearmost body point along x_B [m], [-1, 0].
};

/// One leg link, modelled as a slender rod with its CM on the link axis.
struct LinkParams {
  double mass = 1.0;        ///< [kg], (0, 20].
  double length = 0.18;     ///< Joint-to-joint length [m], (0, 1].
  double com_fraction = 0.5;  ///< CM distance from the proximal joint / length, [0, 1].
};

/// The leg: three links, the leg spring and the joint stops.
struct LegParams {
  LinkParams thigh{2.42, 0.18, 0.5};
  LinkParams shank{0.75, 0.18, 0.2};
  LinkParams foot{0.43, 0.18, 0.3};
  double spring_stiffness = 20000.0;  ///< Both leg springs together [N/m], [0, 1e6].
  double spring_damping = 0.0;        ///< Damping of the stretched spring [N·s/m], [0, 1e4].
  double spring_solid_stiffness = 1.0e6;  ///< Closed-coil (solid) spring in compression [N/m], [0, 1e9].
  double spring_solid_damping = 500.0;    ///< Damping of the solid spring [N·s/m], [0, 1e5].
  double spring_lever = 0.06;  ///< Knee→thigh anchor and ankle→heel distance [m], (0, 0.18].
  double hip_min = -1.2217;    ///< Hip stop, flexion side (thigh forward) [rad], [-2, 0].
  double hip_max = 0.5236;     ///< Hip stop, extension side (thigh back) [rad], [0, 2].
  double knee_min = -2.1049;   ///< Knee stop, most flexed (r = 0.31 m) [rad], [-3, 0].
  double knee_max = -0.5794;   ///< Knee stop, most extended (r = 0.52 m) [rad], [-3, 0].
  double ankle_min = -2.618;   ///< Ankle stop [rad], [-3.1, 0].
  double ankle_max = -0.0873;  ///< Ankle stop [rad], [-3.1, 0].
  double stop_stiffness = 2000.0;  ///< Joint stop stiffness [N·m/rad], [0, 1e6].
  double stop_damping = 10.0;      ///< Joint stop damping [N·m·s/rad], [0, 1e4].
};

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
/// regularized or as elastic stiction.
struct ContactParams {
  FrictionModel friction_model = FrictionModel::kStiction;
  double stiffness = 5.0e6;  ///< k in N = k δ^1.5 (1 + 1.5 c δ̇) [N/m^1.5], (0, 1e9].
  double dissipation = 0.5;  ///< Hunt–Crossley c [s/m], [0, 10].
  double friction = 0.8;     ///< Coulomb coefficient μ [-], [0, 3].
  double slip_velocity = 0.02;  ///< Friction regularisation velocity [m/s], (0, 1].
  double switch_threshold = 5.0;  ///< Foot switch closes above this normal force [N], [0, 200].
  /// Stiction anchor spring [N/m], (0, 1e8]; the stuck toe deflects μN/k at most.
  double tangential_stiffness = 2.0e5;
  /// Stiction anchor damping [N·s/m], (0, 1e5]. Its ratio to the stiffness is
  /// also the time constant with which a sliding anchor follows the toe.
  double tangential_damping = 600.0;
};

/// One electro-hydraulic servo-actuator: servovalve + single-ended cylinder.
struct HydraulicParams {
  double supply_pressure = 14.0e6;   ///< P_s, gauge [Pa], (0, 40e6].
  double tank_pressure = 0.0;        ///< Return line, gauge [Pa], [-0.1e6, 5e6].
  double vapour_pressure = -0.098e6;  ///< Cavitation floor, gauge [Pa], [-0.101325e6, 0].
  double relief_pressure = 15.4e6;   ///< Relief valve cracking pressure, gauge [Pa], (0, 50e6].
  double relief_conductance = 3.5e-10;  ///< Relief flow per Pa above cracking [m³/(s·Pa)], (0, 1e-6].
  double bulk_modulus = 0.69e9;      ///< Effective bulk modulus β_e [Pa], (1e7, 3e9].
  double air_knee_pressure = 0.2e6;  ///< Scale of the low-pressure loss of stiffness [Pa], (0, 5e6].
  double rated_current = 0.010;      ///< Servovalve rated current [A], (0, 1].
  double valve_frequency = 250.0;    ///< Servovalve natural frequency ω_n/2π [Hz], (1, 5000].
  double valve_damping = 0.7;        ///< Servovalve damping ratio ζ [-], (0, 5].
  double rated_flow = 1.99e-4;       ///< Flow at rated current and rated drop [m³/s], (0, 1e-2].
  double rated_drop = 7.0e6;         ///< Total valve drop of the rated flow [Pa], (0, 40e6].
  double flow_regularisation = 1.0e4;  ///< Pressure below which √Δp is linearized [Pa], (0, 1e6].
  double bore_diameter = 14.145e-3;  ///< Cylinder bore [m], (0, 0.2].
  double rod_diameter = 8.0e-3;      ///< Piston rod [m], [0, bore).
  double stroke = 0.115;             ///< Piston stroke [m], (0, 1].
  double dead_volume = 3.0e-6;       ///< Oil volume per chamber at end of stroke [m³], (0, 1e-3].
  double internal_leakage = 2.0e-13;  ///< C_ip [m³/(s·Pa)], [0, 1e-9].
  double external_leakage = 0.0;     ///< C_ep [m³/(s·Pa)], [0, 1e-9].
  double piston_mass = 0.15;         ///< m_c: piston, rod and oil [kg], [0, 10].
  double coulomb_friction = 40.0;    ///< Seal Coulomb friction [N], [0, 1000].
  double viscous_friction = 100.0;   ///< Viscous friction [N·s/m], [0, 1e5].
  double friction_velocity = 0.005;  ///< Coulomb regularisation velocity [m/s], (0, 1].
  double moment_arm = 0.06;          ///< Constant moment arm on the joint [m], (0, 0.5].
  double stroke_margin = 0.005;      ///< Piston travel left at each joint stop [m], [0, 0.1].

  double capArea() const;  ///< A1 = π D²/4 [m²].
  double rodArea() const;  ///< A2 = A1 − π d²/4 [m²].
  /// K_v of one valve land: Q = K_v u √Δp with u ∈ [−1, 1] [m³/(s·√Pa)].
  double flowGain() const;
};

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

/// Integrator and sampling settings of a simulation.
struct SimulationParams {
  IntegratorScheme integrator = IntegratorScheme::kSampled;
  double gravity = 9.80665;        ///< [m/s²], [0, 30].
  double accuracy = 1.0e-4;        ///< Integrator relative accuracy [-], [1e-12, 1e-1].
  double control_period = 0.0005;  ///< Controller sample period, ZOH [s], (0, 0.1].
  double output_interval = 0.001;  ///< Time-series sample interval [s], (0, 1].
  double fall_hip_height = 0.12;   ///< Fall when the hip is lower [m], [0, 1].
  double fall_pitch = 1.0472;      ///< Fall when |φ| is larger [rad], (0, 3.2].
};

/// The whole model.
struct ModelParams {
  BodyParams body;
  LegParams leg;
  ContactParams contact;
  HydraulicParams hydraulics;  ///< Shared by the hip and knee actuators.
  SimulationParams simulation;
};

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

}  // namespace hoptune::sim
