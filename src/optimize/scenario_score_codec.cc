#include "optimize/scenario_score_codec.h"

#include "parallel/byte_codec.h"

namespace hoptune::optimize {
namespace {

// The layout the codec below covers (x86-64, libstdc++). A failing assertion
// means a field was added to one of these structs: encode and decode it
// below, then update the size.
static_assert(sizeof(Terms) == 8 * sizeof(double), "Terms changed: update the codec");
static_assert(sizeof(sim::GaitMetrics) == 160, "GaitMetrics changed: update the codec");
static_assert(sizeof(ScenarioScore) == 336, "ScenarioScore changed: update the codec");

void put(parallel::ByteWriter& w, const Terms& t) {
  for (double v : {t.speed_rms, t.period, t.apex, t.pitch, t.hop_variation, t.cost_of_transport,
                   t.energy_per_hop, t.spectral_radius})
    w.f64(v);
}

Terms getTerms(parallel::ByteReader& r) {
  Terms t;
  for (double* v : {&t.speed_rms, &t.period, &t.apex, &t.pitch, &t.hop_variation,
                    &t.cost_of_transport, &t.energy_per_hop, &t.spectral_radius})
    *v = r.f64();
  return t;
}

void put(parallel::ByteWriter& w, const sim::GaitMetrics& m) {
  w.i32(m.hops);
  w.boolean(m.fell);
  w.str(m.end_reason);
  w.str(m.fall_detail);
  for (double v : {m.duration, m.mean_speed, m.speed_error, m.mean_period, m.mean_stance_time,
                   m.mean_apex_height, m.pitch_min, m.pitch_max, m.supply_energy_per_hop,
                   m.cost_of_transport})
    w.f64(v);
  w.boolean(m.steady);
  w.i32(m.hops_to_converge);
}

sim::GaitMetrics getMetrics(parallel::ByteReader& r) {
  sim::GaitMetrics m;
  m.hops = r.i32();
  m.fell = r.boolean();
  m.end_reason = r.str();
  m.fall_detail = r.str();
  for (double* v : {&m.duration, &m.mean_speed, &m.speed_error, &m.mean_period,
                    &m.mean_stance_time, &m.mean_apex_height, &m.pitch_min, &m.pitch_max,
                    &m.supply_energy_per_hop, &m.cost_of_transport})
    *v = r.f64();
  m.steady = r.boolean();
  m.hops_to_converge = r.i32();
  return m;
}

}  // namespace

std::string encodeScenarioScore(const ScenarioScore& s) {
  parallel::ByteWriter w;
  w.str(s.label);
  w.boolean(s.failed);
  w.str(s.reason);
  w.f64(s.cost);
  w.f64s(s.constraints);
  put(w, s.terms);
  put(w, s.metrics);
  w.f64(s.leg_angle_max);
  return w.take();
}

ScenarioScore decodeScenarioScore(const std::string& bytes) {
  parallel::ByteReader r(bytes);
  ScenarioScore s;
  s.label = r.str();
  s.failed = r.boolean();
  s.reason = r.str();
  s.cost = r.f64();
  s.constraints = r.f64s();
  s.terms = getTerms(r);
  s.metrics = getMetrics(r);
  s.leg_angle_max = r.f64();
  r.finish();
  return s;
}

}  // namespace hoptune::optimize
