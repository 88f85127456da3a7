#include "doe/scenario_sections.h"

#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <utility>

#include "doe/yaml_reader.h"
#include "sim/vo_error/thesis_models.h"

namespace vodoe::doe {

namespace {

using sim::NoiseCoefficients;

// A number of the flight or error-model sections is a physical quantity: .nan or .inf there
// (a noise coefficient N: [.nan, …]) would fly — or hang — on a value that means nothing.
void RequireFinite(const YamlReader& r, const std::string& key, double value) {
  if (!std::isfinite(value)) {
    std::ostringstream v;
    v << value;
    r.Fail(key, "expected a finite number, found " + v.str());
  }
}

Eigen::Vector3d Vector3(const YamlReader& r, const std::string& key, const Eigen::Vector3d& fallback) {
  if (!r.Has(key)) return fallback;
  const std::vector<double> v = r.List<double>(key);
  if (v.size() != 3) r.Fail(key, "expected a list of 3 numbers (x, y, z), found " + std::to_string(v.size()));
  for (const double x : v) RequireFinite(r, key, x);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void Read(const YamlReader& r, const std::string& key, double& value) {
  value = r.Get<double>(key, value);
  if (r.Has(key)) RequireFinite(r, key, value);
}
void Read(const YamlReader& r, const std::string& key, int& value) { value = r.Get<int>(key, value); }
void Read(const YamlReader& r, const std::string& key, bool& value) { value = r.Get<bool>(key, value); }
void Read(const YamlReader& r, const std::string& key, Eigen::Vector3d& value) { value = Vector3(r, key, value); }

// Runs a sim validation and turns its std::invalid_argument into an error at this section.
template <typename F>
void Check(const YamlReader& r, F&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    r.Fail("", e.what());
  }
}

void ParseVehicle(const YamlReader& r, sim::QuadrotorParams& p) {
  r.AllowKeys({"mass", "size", "inertia", "arm_length", "thrust_coefficient", "drag_torque_coefficient",
               "motor_time_constant", "omega_min", "omega_max", "linear_drag", "gravity"});
  Read(r, "mass", p.mass);
  Read(r, "size", p.size);
  Read(r, "inertia", p.inertia);
  Read(r, "arm_length", p.arm_length);
  Read(r, "thrust_coefficient", p.thrust_coefficient);
  Read(r, "drag_torque_coefficient", p.drag_torque_coefficient);
  Read(r, "motor_time_constant", p.motor_time_constant);
  Read(r, "omega_min", p.omega_min);
  Read(r, "omega_max", p.omega_max);
  Read(r, "linear_drag", p.linear_drag);
  Read(r, "gravity", p.gravity);
  Check(r, [&] { p.Validate(); });
}

void ParseTrajectory(const YamlReader& r, sim::FlightOptions& f) {
  r.AllowKeys({"kind", "line_length", "line_bearing", "circle_radius", "circle_center_bearing", "laps", "circle_time", "direction",
               "climb_speed", "cruise_speed", "ramp_time", "hover_time", "ground_time", "yaw_rate", "fixed_yaw",
               "waypoints", "speed"});
  // A flight.cells entry's trajectory keeps the flight section's kind unless it names one.
  const std::string kind = r.Get<std::string>("kind", f.use_waypoints ? "waypoints" : "thesis");
  if (kind != "thesis" && kind != "waypoints") r.Fail("kind", "expected 'thesis' or 'waypoints', found '" + kind + "'");
  f.use_waypoints = kind == "waypoints";
  sim::ThesisTrajectoryOptions& t = f.trajectory;
  Read(r, "line_length", t.line_length);
  Read(r, "line_bearing", t.line_bearing);
  Read(r, "circle_radius", t.circle_radius);
  Read(r, "circle_center_bearing", t.circle_center_bearing);
  Read(r, "laps", t.laps);
  Read(r, "circle_time", t.circle_time);
  Read(r, "direction", t.direction);
  Read(r, "climb_speed", t.climb_speed);
  Read(r, "cruise_speed", t.cruise_speed);
  Read(r, "ramp_time", t.ramp_time);
  Read(r, "hover_time", t.hover_time);
  Read(r, "ground_time", t.ground_time);
  Read(r, "yaw_rate", t.yaw_rate);
  Read(r, "fixed_yaw", t.fixed_yaw);
  Check(r, [&] { t.Validate(); });
  sim::WaypointTrajectoryOptions& w = f.waypoints;
  w.hover_time = t.hover_time;
  w.yaw_rate = t.yaw_rate;
  w.fixed_yaw = t.fixed_yaw;
  Read(r, "speed", w.speed);
  if (r.Has("waypoints")) {
    const YAML::Node list = r.Node()["waypoints"];
    if (!list.IsSequence()) r.Fail("waypoints", "expected a list of [x, y, z] points");
    w.waypoints.clear();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "waypoints[" + std::to_string(i) + "]";
      if (!list[i].IsSequence() || list[i].size() != 3) r.Fail("waypoints", "point " + std::to_string(i) + " must be a list of 3 numbers");
      w.waypoints.emplace_back(r.As<double>(list[i][0], key), r.As<double>(list[i][1], key), r.As<double>(list[i][2], key));
    }
  }
  if (f.use_waypoints && w.waypoints.size() < 2) r.Fail("waypoints", "kind 'waypoints' needs a list of at least 2 points");
}

// The settings of what a flight is — of the flight section and of a flight.cells entry.
void ParseFlightOptions(const YamlReader& r, sim::FlightOptions& f);

void ParseFlight(const YamlReader& r, SimulationSections& s) {
  // cells: per-cell settings, read with the factors (ParseCellFlight).
  r.AllowKeys({"factors", "physics_rate", "thrust_margin", "record_mocap", "reuse", "reuse_block", "arena",
               "trajectory", "vehicle", "controller", "estimator", "mocap", "vo", "disturbance", "cells"});
  sim::FlightOptions& f = s.flight;
  if (r.Has("reuse")) {
    const std::string reuse = r.Get<std::string>("reuse", "none");
    if (reuse == "none") {
      s.reuse.mode = FlightReuse::kNone;
    } else if (reuse == "cell") {
      s.reuse.mode = FlightReuse::kCell;
    } else {
      r.Fail("reuse", "expected 'none' or 'cell', found '" + reuse + "'");
    }
  }
  Read(r, "reuse_block", s.reuse.block);
  if (s.reuse.block < 0) {
    r.Fail("reuse_block", "expected 0 (one flight per design point) or a positive number of replicates, found " +
                              std::to_string(s.reuse.block));
  }
  Read(r, "record_mocap", f.record_mocap);
  if (r.Has("factors")) {
    const YamlReader m = r.Child("factors");
    m.AllowKeys({"height", "tav", "yaw_following", "yaw_following_on", "fixed_height", "fixed_tav",
                 "fixed_yaw_following"});
    FlightFactorNames& n = s.factors;
    n.height = m.Get<std::string>("height", n.height);
    n.tav = m.Get<std::string>("tav", n.tav);
    n.yaw_following = m.Get<std::string>("yaw_following", n.yaw_following);
    n.yaw_following_on = m.Get<std::string>("yaw_following_on", n.yaw_following_on);
    Read(m, "fixed_height", n.fixed_height);
    Read(m, "fixed_tav", n.fixed_tav);
    Read(m, "fixed_yaw_following", n.fixed_yaw_following);
  }
  ParseFlightOptions(r, f);
}

void ParseFlightOptions(const YamlReader& r, sim::FlightOptions& f) {
  Read(r, "physics_rate", f.physics_rate);
  Read(r, "thrust_margin", f.thrust_margin);
  if (r.Has("arena")) {
    const YamlReader a = r.Child("arena");
    a.AllowKeys({"min", "max", "margin"});
    Read(a, "min", f.arena.min_corner);
    Read(a, "max", f.arena.max_corner);
    Read(a, "margin", f.arena_margin);
    Check(a, [&] { f.arena.Validate(); });
  }
  if (r.Has("trajectory")) ParseTrajectory(r.Child("trajectory"), f);
  if (r.Has("vehicle")) ParseVehicle(r.Child("vehicle"), f.vehicle);
  if (r.Has("controller")) {
    const YamlReader c = r.Child("controller");
    c.AllowKeys({"position_bandwidth", "position_damping", "attitude_bandwidth", "attitude_damping", "max_tilt"});
    Read(c, "position_bandwidth", f.controller.position_bandwidth);
    Read(c, "position_damping", f.controller.position_damping);
    Read(c, "attitude_bandwidth", f.controller.attitude_bandwidth);
    Read(c, "attitude_damping", f.controller.attitude_damping);
    Read(c, "max_tilt", f.controller.max_tilt);
    Check(c, [&] { f.controller.Validate(); });
  }
  if (r.Has("estimator")) {
    const YamlReader e = r.Child("estimator");
    e.AllowKeys({"alpha", "beta"});
    Read(e, "alpha", f.estimator.alpha);
    Read(e, "beta", f.estimator.beta);
  }
  if (r.Has("mocap")) {
    const YamlReader m = r.Child("mocap");
    m.AllowKeys({"rate", "position_noise", "attitude_noise"});
    Read(m, "rate", f.mocap.rate);
    Read(m, "position_noise", f.mocap.position_noise);
    Read(m, "attitude_noise", f.mocap.attitude_noise);
    Check(m, [&] { f.mocap.Validate(); });
  }
  if (r.Has("vo")) {
    const YamlReader v = r.Child("vo");
    v.AllowKeys({"rate", "jitter"});
    Read(v, "rate", f.vo.rate);
    Read(v, "jitter", f.vo.jitter);
    Check(v, [&] { f.vo.Validate(); });
  }
  if (r.Has("disturbance")) {
    const YamlReader d = r.Child("disturbance");
    d.AllowKeys({"mean_wind", "gust_std", "gust_time_constant", "actuator_noise", "actuator_time_constant",
                 "gyro_noise"});
    Read(d, "mean_wind", f.disturbance.mean_wind);
    Read(d, "gust_std", f.disturbance.gust_std);
    Read(d, "gust_time_constant", f.disturbance.gust_time_constant);
    Read(d, "actuator_noise", f.disturbance.actuator_noise);
    Read(d, "actuator_time_constant", f.disturbance.actuator_time_constant);
    Read(d, "gyro_noise", f.disturbance.gyro_noise);
    Check(d, [&] { f.disturbance.Validate(); });
  }
  // FlightOptions::Validate names the quantity, not its line: the flight-wide numbers it checks
  // are checked alone first (defaults but that value), so that the error stands at their key.
  if (r.Has("physics_rate") || r.Has("thrust_margin")) {
    sim::FlightOptions rate, margin;
    rate.physics_rate = f.physics_rate;
    margin.thrust_margin = f.thrust_margin;
    for (const auto& [key, alone] : {std::pair<const char*, const sim::FlightOptions*>{"physics_rate", &rate},
                                     std::pair<const char*, const sim::FlightOptions*>{"thrust_margin", &margin}}) {
      if (!r.Has(key)) continue;
      try {
        alone->Validate();
      } catch (const std::invalid_argument& e) {
        r.Fail(key, e.what());
      }
    }
  }
  Check(r, [&] { f.Validate(); });
  // Rates beyond any quadrotor simulation or sensor, which would only make every flight hang for
  // hours (issue 25: physics_rate 1e9 ran on after the journal existed). The work of rates below
  // the bound is estimated against the run's limits (doe/resource_limits.h) before it starts.
  constexpr double kMaxRate = 1e5;
  auto bounded = [&](const YamlReader& at, const char* key, double rate) {
    if (rate > kMaxRate) {
      std::ostringstream msg;
      msg << rate << " Hz is beyond the " << kMaxRate << " Hz that vodoe simulates; give a rate of at most 100 kHz";
      at.Fail(key, msg.str());
    }
  };
  bounded(r, "physics_rate", f.physics_rate);
  if (r.Has("vo")) bounded(r.Child("vo"), "rate", f.vo.rate);
  if (r.Has("mocap")) bounded(r.Child("mocap"), "rate", f.mocap.rate);
}

sim::LinearCoefficientModel ParseLinearModel(const YamlReader& r) {
  r.AllowKeys({"terms", "coef"});
  sim::LinearCoefficientModel m;
  m.present = true;
  m.terms = r.List<std::string>("terms");
  m.coef = r.List<double>("coef");
  if (m.coef.size() != m.terms.size() + 1) {
    r.Fail("coef", "expected " + std::to_string(m.terms.size() + 1) + " coefficients (the intercept, then one per term), found " +
                       std::to_string(m.coef.size()));
  }
  return m;
}

void ParseModelSet(const YamlReader& r, sim::CoefficientModels& models) {
  r.AllowKeys({"N", "K", "T_B", "Q_B", "R"});
  for (int c = 0; c < 5; ++c) {
    const std::string name = sim::kNoiseCoefficientNames[c];
    for (int a = 0; a < 3; ++a) models[c][a] = sim::LinearCoefficientModel{};
    if (!r.Has(name)) continue;
    const YamlReader per_axis = r.Child(name);
    per_axis.AllowKeys({"x", "y", "z"});
    for (int a = 0; a < 3; ++a) {
      if (per_axis.Has(sim::kAxisNames[a])) models[c][a] = ParseLinearModel(per_axis.Child(sim::kAxisNames[a]));
    }
  }
}

// error_model.noise.scale s: every term of the Allan deviation × s, so N, K and R × s and the
// Gauss–Markov intensity Q_B × s² (eq. 2.17 is proportional to Q_B; T_B is kept). Applied to the
// coefficients given (cells) and to the models' coefficients (a linear model scaled term by term
// is the scaled model, and s > 0 keeps every sign, so the non-positive policy acts as on the
// unscaled values); the truth stored with each flight is then the scaled coefficients.
void ScaleNoise(double s, ErrorModelSection& e) {
  const double factor[5] = {s, s, 1.0, s * s, s};  // N, K, T_B, Q_B, R
  for (sim::CoefficientModels* models : {&e.noise_models.without_yf, &e.noise_models.with_yf}) {
    for (int c = 0; c < 5; ++c) {
      for (auto& axis : (*models)[static_cast<std::size_t>(c)]) {
        for (double& coef : axis.coef) coef *= factor[c];
      }
    }
  }
  for (CellNoiseCoefficients& cell : e.cells) {
    for (NoiseCoefficients& n : cell.coefficients) {
      n.N *= s;
      n.K *= s;
      n.Q_B *= s * s;
      n.R *= s;
    }
  }
}

void ParseNoise(const YamlReader& r, ErrorModelSection& e) {
  r.AllowKeys({"source", "non_positive_policy", "models", "cells", "scale"});
  const double scale = r.Get<double>("scale", 1.0);
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    r.Fail("scale", "expected a factor greater than 0 on every noise coefficient, found " + r.Node()["scale"].Scalar());
  }
  const std::string source = r.Get<std::string>("source", "thesis");
  if (source == "thesis") {
    e.noise_source = ErrorModelSection::NoiseSource::kThesis;
  } else if (source == "models") {
    e.noise_source = ErrorModelSection::NoiseSource::kModels;
  } else if (source == "cells") {
    e.noise_source = ErrorModelSection::NoiseSource::kCells;
  } else {
    r.Fail("source", "expected 'thesis', 'models' or 'cells', found '" + source + "'");
  }
  const std::string policy = r.Get<std::string>("non_positive_policy", "error");
  if (policy == "thesis") {
    e.policy = sim::NonPositivePolicy::kThesis;
  } else if (policy == "error") {
    e.policy = sim::NonPositivePolicy::kError;
  } else {
    r.Fail("non_positive_policy", "expected 'thesis' (|N|, |K|, |R|, Gauss-Markov dropped where T_B or Q_B <= 0) or "
                                  "'error', found '" + policy + "'");
  }
  if (e.noise_source == ErrorModelSection::NoiseSource::kModels) {
    const YamlReader m = r.Child("models");
    m.AllowKeys({"without_yf", "with_yf"});
    ParseModelSet(m.Child("without_yf"), e.noise_models.without_yf);
    if (m.Has("with_yf")) {
      ParseModelSet(m.Child("with_yf"), e.noise_models.with_yf);
    } else {
      e.noise_models.with_yf = e.noise_models.without_yf;
    }
  } else if (r.Has("models")) {
    r.Fail("models", "models are read only with source: models");
  }
  if (e.noise_source == ErrorModelSection::NoiseSource::kCells) {
    const auto cells = r.Sequence("cells");
    if (cells.empty()) r.Fail("cells", "source: cells needs a list of cells with their coefficients");
    for (const YamlReader& c : cells) {
      c.AllowKeys({"design_point", "N", "K", "T_B", "Q_B", "R"});
      CellNoiseCoefficients cell;
      cell.design_point = c.Require<int>("design_point");
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d v = Vector3(c, sim::kNoiseCoefficientNames[k], Eigen::Vector3d::Zero());
        for (int a = 0; a < 3; ++a) {
          NoiseCoefficients& n = cell.coefficients[a];
          double* fields[5] = {&n.N, &n.K, &n.T_B, &n.Q_B, &n.R};
          *fields[k] = v[a];
        }
      }
      e.cells.push_back(cell);
    }
  }
  if (scale != 1.0) ScaleNoise(scale, e);
}

Eigen::Matrix3d Matrix3(const YamlReader& r, const std::string& key) {
  const YAML::Node m = r.Node()[key];
  Eigen::Matrix3d out;
  if (!m.IsSequence() || m.size() != 3) r.Fail(key, "expected a 3 x 3 matrix as a list of 3 rows");
  for (int i = 0; i < 3; ++i) {
    if (!m[i].IsSequence() || m[i].size() != 3) r.Fail(key, "row " + std::to_string(i) + " must have 3 entries");
    for (int j = 0; j < 3; ++j) out(i, j) = r.As<double>(m[i][j], key);
  }
  return out;
}

// An affine matrix: a 3 × 3 list of [constant, slope] pairs, as in thesis_models.yaml.
void AffineMatrix3(const YamlReader& r, const std::string& key, Eigen::Matrix3d& m0, Eigen::Matrix3d& m1) {
  const YAML::Node m = r.Node()[key];
  if (!m.IsSequence() || m.size() != 3) r.Fail(key, "expected 3 rows of 3 [constant, slope] pairs");
  for (int i = 0; i < 3; ++i) {
    if (!m[i].IsSequence() || m[i].size() != 3) r.Fail(key, "row " + std::to_string(i) + " must have 3 entries");
    for (int j = 0; j < 3; ++j) {
      if (!m[i][j].IsSequence() || m[i][j].size() != 2) r.Fail(key, "each entry must be a [constant, slope] pair");
      m0(i, j) = r.As<double>(m[i][j][0], key);
      m1(i, j) = r.As<double>(m[i][j][1], key);
    }
  }
}

void ParseStateSpace(const YamlReader& r, ErrorModelSection& e) {
  r.AllowKeys({"source", "variable", "input", "innovation_std", "innovation_covariance", "A", "B", "C", "K"});
  const std::string source = r.Get<std::string>("source", "thesis");
  if (source != "thesis" && source != "matrices") r.Fail("source", "expected 'thesis' or 'matrices', found '" + source + "'");
  sim::StateSpaceErrorModel& m = e.state_space;
  if (source == "matrices") {
    for (const char* k : {"A", "B", "C", "K"}) {
      if (!r.Has(k)) r.Fail("", std::string("source: matrices needs the key '") + k + "'");
    }
    AffineMatrix3(r, "A", m.a0, m.a1);
    AffineMatrix3(r, "B", m.b0, m.b1);
    AffineMatrix3(r, "C", m.c0, m.c1);
    AffineMatrix3(r, "K", m.k0, m.k1);
  } else {
    for (const char* k : {"A", "B", "C", "K"}) {
      if (r.Has(k)) r.Fail(k, "matrices are read only with source: matrices");
    }
  }
  m.variable = r.Get<std::string>("variable", m.variable);
  const std::string input = r.Get<std::string>("input", "vo_position");
  if (input != "vo_position" && input != "true_position") {
    r.Fail("input", "expected 'vo_position' or 'true_position', found '" + input + "'");
  }
  e.state_space_input_is_truth = input == "true_position";
  if (r.Has("innovation_std") && r.Has("innovation_covariance")) {
    r.Fail("innovation_covariance", "give innovation_std or innovation_covariance, not both");
  }
  if (r.Has("innovation_std")) {
    const Eigen::Vector3d sd = Vector3(r, "innovation_std", Eigen::Vector3d::Zero());
    if ((sd.array() < 0.0).any()) r.Fail("innovation_std", "standard deviations must not be negative");
    m.innovation_covariance = sd.cwiseProduct(sd).asDiagonal();
  }
  if (r.Has("innovation_covariance")) m.innovation_covariance = Matrix3(r, "innovation_covariance");
}

// A list of positive numbers under `key` of r.
std::vector<double> PositiveList(const YamlReader& r, const std::string& key) {
  if (!r.Has(key)) r.Fail("", "the key '" + key + "' is required");
  const std::vector<double> v = r.List<double>(key);
  if (v.empty()) r.Fail(key, "expected a list of numbers");
  return v;
}

void ParseSpectral(const YamlReader& r, ErrorModelSection& e) {
  r.AllowKeys({"cells"});
  const auto cells = r.Sequence("cells");
  if (cells.empty()) r.Fail("cells", "the spectral model needs a list of cells (vodoe fit writes them)");
  for (const YamlReader& c : cells) {
    c.AllowKeys({"levels", "frequencies", "psd", "flight_to_flight", "logged"});
    SpectralCell cell;
    if (c.Has("levels")) {
      const YamlReader levels = c.Child("levels");
      for (const auto& item : levels.Node()) {
        const std::string name = item.first.as<std::string>();
        if (!item.second.IsScalar()) levels.Fail(name, "expected the level of factor '" + name + "'");
        cell.levels[name] = item.second.Scalar();
      }
    }
    cell.model.frequencies = PositiveList(c, "frequencies");
    const YamlReader psd = c.Child("psd");
    psd.AllowKeys({"x", "y", "z"});
    for (int a = 0; a < 3; ++a) cell.model.psd[static_cast<std::size_t>(a)] = PositiveList(psd, sim::kAxisNames[static_cast<std::size_t>(a)]);
    if (c.Has("flight_to_flight")) {
      const YamlReader v = c.Child("flight_to_flight");
      v.AllowKeys({"frequencies", "sd", "dof", "sampling_sd", "sampling_duration"});
      Read(v, "dof", cell.model.variation_dof);
      cell.model.variation_frequencies = PositiveList(v, "frequencies");
      const auto per_axis = [&v](const std::string& key, std::array<std::vector<double>, 3>& out) {
        const YamlReader sd = v.Child(key);
        sd.AllowKeys({"x", "y", "z"});
        for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(a)] = sd.List<double>(sim::kAxisNames[static_cast<std::size_t>(a)]);
      };
      per_axis("sd", cell.model.variation_sd);
      if (v.Has("sampling_sd")) {
        per_axis("sampling_sd", cell.model.variation_sampling_sd);
        if (!v.Has("sampling_duration")) v.Fail("sampling_sd", "sampling_sd needs sampling_duration (the flight length it holds for, s)");
        Read(v, "sampling_duration", cell.model.variation_sampling_duration);
      } else if (v.Has("sampling_duration")) {
        v.Fail("sampling_duration", "sampling_duration without sampling_sd");
      }
    }
    Check(c, [&] { cell.model.Validate(); });
    if (c.Has("logged")) {
      const YamlReader logged = c.Child("logged");
      logged.AllowKeys({"flights", "duration", "rate"});
      Read(logged, "flights", cell.logged_flights);
      Read(logged, "duration", cell.logged_duration);
      Read(logged, "rate", cell.logged_rate);
    }
    for (const SpectralCell& other : e.spectral_cells) {
      if (other.levels == cell.levels) c.Fail("levels", "two cells of the spectral model have the same levels");
    }
    e.spectral_cells.push_back(std::move(cell));
  }
}

void ParseErrorModel(const YamlReader& r, ErrorModelSection& e) {
  r.AllowKeys({"components", "noise", "state_space", "spectral", "physical"});
  if (r.Has("components")) {
    const std::vector<std::string> parts = r.List<std::string>("components");
    if (parts.empty()) r.Fail("components", "expected at least one of noise, state_space, spectral, physical");
    e.use_noise = e.use_state_space = e.use_physical = e.use_spectral = false;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const std::string& p = parts[k];
      // Named twice is a typing error (meant another component?), not "use it more".
      for (std::size_t j = 0; j < k; ++j) {
        if (parts[j] == p) {
          r.Fail("components", "the component '" + p + "' is listed twice (items " + std::to_string(j + 1) + " and " +
                                   std::to_string(k + 1) + "); list each of noise, state_space, spectral, physical once");
        }
      }
      if (p == "noise") {
        e.use_noise = true;
      } else if (p == "state_space") {
        e.use_state_space = true;
      } else if (p == "physical") {
        e.use_physical = true;
      } else if (p == "spectral") {
        e.use_spectral = true;
      } else {
        r.Fail("components", "unknown component '" + p + "'; expected noise, state_space, spectral or physical");
      }
    }
  }
  if (r.Has("spectral")) ParseSpectral(r.Child("spectral"), e);
  if (e.use_spectral && e.spectral_cells.empty()) {
    r.Fail("components", "the spectral component needs error_model.spectral with its cells");
  }
  if (r.Has("noise")) ParseNoise(r.Child("noise"), e);
  if (r.Has("state_space")) ParseStateSpace(r.Child("state_space"), e);
  if (r.Has("physical")) {
    const YamlReader p = r.Child("physical");
    p.AllowKeys({"distance_drift", "yaw_drift", "depth_coefficient"});
    Read(p, "distance_drift", e.physical.distance_drift);
    Read(p, "yaw_drift", e.physical.yaw_drift);
    Read(p, "depth_coefficient", e.physical.depth_coefficient);
    Check(p, [&] { e.physical.Validate(); });
  }
}

}  // namespace

sim::FlightOptions ParseCellFlight(const YamlReader& entry, const sim::FlightOptions& flight) {
  for (const char* campaign_wide : {"factors", "reuse", "reuse_block", "record_mocap", "cells"}) {
    if (entry.Has(campaign_wide)) {
      entry.Fail(campaign_wide, std::string("a flight.cells entry sets what a cell's flight is, not how the campaign "
                                            "flies; give ") + campaign_wide + " in the flight section");
    }
  }
  // The results file and the analysis hold one VO and one MOCAP rate per campaign.
  for (const char* sensor : {"vo", "mocap"}) {
    if (entry.Has(sensor)) {
      entry.Fail(sensor, std::string("the sensor rates are the campaign's (its results file stores one); give ") + sensor +
                             " in the flight section");
    }
  }
  entry.AllowKeys({"levels", "physics_rate", "thrust_margin", "arena", "trajectory", "vehicle", "controller", "estimator",
                   "disturbance"});
  sim::FlightOptions f = flight;
  ParseFlightOptions(entry, f);
  return f;
}

SimulationSections::SimulationSections() {
  error_model.noise_models = sim::ThesisNoiseModels();
  error_model.state_space = sim::ThesisStateSpaceModel();
}

void ParseSimulationSections(const YamlReader& root, SimulationSections& sections) {
  if (root.Has("flight")) ParseFlight(root.Child("flight"), sections);
  if (root.Has("error_model")) ParseErrorModel(root.Child("error_model"), sections.error_model);
}

const char* FlightReuseName(FlightReuse r) { return r == FlightReuse::kCell ? "cell" : "none"; }

}  // namespace vodoe::doe
