#include "sim/vo_error/vo_error_model.h"

#include <array>
#include <optional>

#include "sim/vo_error/fundamental_noise.h"

namespace vodoe::sim {

namespace {
StreamKey With(StreamKey key, StreamId id, std::uint32_t substream) {
  key.stream = id;
  key.substream = substream;
  return key;
}
}  // namespace

VoErrorSeries GenerateVoError(const VoErrorParameters& p, const Eigen::MatrixX3d& truth, const Eigen::VectorXd& yaw,
                              const StreamKey& base) {
  const Eigen::Index n = truth.rows();
  VoErrorSeries s;
  s.total = s.noise = s.state_space = s.physical = s.spectral = Eigen::MatrixX3d::Zero(n, 3);
  if (p.use_noise) {
    for (int a = 0; a < 3; ++a) {
      FundamentalNoise gen(p.noise[a], p.rate, With(base, StreamId::kVoError, a));
      for (Eigen::Index j = 0; j < n; ++j) s.noise(j, a) = gen.Next();
    }
  }
  if (p.use_spectral) s.spectral = GenerateSpectralError(p.spectral, p.rate, n, With(base, StreamId::kSpectralError, 0));
  if (p.use_physical) {
    PhysicalErrorGenerator gen(p.physical, With(base, StreamId::kPhysicalError, 0));
    for (Eigen::Index j = 0; j < n; ++j) s.physical.row(j) = gen.Next(truth.row(j).transpose(), yaw[j]).transpose();
  }
  if (p.use_state_space) {
    StateSpaceErrorGenerator gen(p.state_space, With(base, StreamId::kInnovation, 0));
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Vector3d y = gen.Output();
      s.state_space.row(j) = y.transpose();
      const Eigen::Vector3d truth_j = truth.row(j).transpose();
      const Eigen::Vector3d others = (s.noise.row(j) + s.physical.row(j) + s.spectral.row(j)).transpose();
      gen.Advance(p.state_space_input_is_truth ? truth_j : Eigen::Vector3d(truth_j + y + others));
    }
  }
  s.total = s.noise + s.state_space + s.physical + s.spectral;
  return s;
}

}  // namespace vodoe::sim
