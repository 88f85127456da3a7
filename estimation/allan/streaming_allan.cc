#include "estimation/allan/streaming_allan.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

// Samples appended to the window between two passes over the levels.
constexpr std::int64_t kBlock = 65536;

double SquaredSecondDifferences(const double* s, std::int64_t m, std::int64_t begin, std::int64_t end,
                                std::int64_t stride) {
  double acc = 0.0;
  if (stride == 1) {
#pragma omp simd reduction(+ : acc)
    for (std::int64_t k = begin; k < end; ++k) {
      const double d = (s[k + 2 * m] - s[k + m]) - (s[k + m] - s[k]);
      acc += d * d;
    }
  } else {
    for (std::int64_t k = begin; k < end; k += stride) {
      const double d = (s[k + 2 * m] - s[k + m]) - (s[k + m] - s[k]);
      acc += d * d;
    }
  }
  return acc;
}

}  // namespace

StreamingAllanVariance::StreamingAllanVariance(double rate_hz, const StreamingAllanOptions& options)
    : rate_hz_(rate_hz), options_(options) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream msg;
    msg << "The sample rate is " << rate_hz << " Hz; it must be a positive finite number.";
    throw std::invalid_argument(msg.str());
  }
  if (options.max_m < 1) {
    throw std::invalid_argument("The streaming Allan variance needs max_m >= 1; got " + std::to_string(options.max_m) + ".");
  }
  if (options.estimator == AllanEstimator::kModified) {
    throw std::invalid_argument("The streaming Allan variance supports oadev and adev, not mdev.");
  }
  for (std::int64_t m = 1; m <= options.max_m; m *= 2) m_.push_back(m);
  sums_.assign(m_.size(), 0.0);
  terms_.assign(m_.size(), 0);
  window_.reserve(static_cast<std::size_t>(2 * m_.back() + 2 * kBlock + 1));
  window_.push_back(0.0);  // S_0
}

void StreamingAllanVariance::Add(const Eigen::Ref<const Eigen::VectorXd>& chunk) { Add(chunk.data(), chunk.size()); }

void StreamingAllanVariance::Add(const double* samples, std::int64_t count) {
  for (std::int64_t i = 0; i < count; ++i) {
    const double y = samples[i];
    if (!std::isfinite(y)) {
      std::ostringstream msg;
      msg << "Sample " << length_ << " (t = " << static_cast<double>(length_) / rate_hz_ << " s) is " << y
          << "; every sample of an Allan-variance input must be finite.";
      throw std::invalid_argument(msg.str());
    }
    if (length_ == 0) offset_ = y;
    // Kahan-compensated S_{k+1} = S_k + (y_k − y_0).
    const double v = (y - offset_) - c_;
    const double t = s_ + v;
    c_ = (t - s_) - v;
    s_ = t;
    window_.push_back(s_);
    ++length_;
    if (static_cast<std::int64_t>(window_.size()) >= 2 * m_.back() + 2 * kBlock) Process();
  }
}

void StreamingAllanVariance::Process() {
  const std::int64_t last = base_ + static_cast<std::int64_t>(window_.size()) - 1;  // index of the newest S
  const double* s = window_.data() - base_;  // s[k] is S_k for base_ <= k <= last
  for (std::size_t l = 0; l < m_.size(); ++l) {
    const std::int64_t m = m_[l];
    const std::int64_t stride = options_.estimator == AllanEstimator::kOverlapping ? 1 : m;
    // Next start index k of this level: every k < next has been summed.
    std::int64_t next = terms_[l] * stride;
    const std::int64_t end = last - 2 * m + 1;  // k < end have S_{k+2m} available
    if (end <= next) continue;
    const std::int64_t count = (end - next + stride - 1) / stride;
    sums_[l] += SquaredSecondDifferences(s, m, next, end, stride);
    terms_[l] += count;
  }
  // Keep what the largest level still needs: S_k for k >= last + 1 − 2·m_top (and the next start).
  std::int64_t keep_from = last;
  for (std::size_t l = 0; l < m_.size(); ++l) {
    const std::int64_t stride = options_.estimator == AllanEstimator::kOverlapping ? 1 : m_[l];
    keep_from = std::min(keep_from, terms_[l] * stride);
  }
  keep_from = std::max(keep_from, base_);
  if (keep_from > base_) {
    window_.erase(window_.begin(), window_.begin() + (keep_from - base_));
    base_ = keep_from;
  }
}

AllanResult StreamingAllanVariance::Result() const {
  if (length_ < 2) {
    std::ostringstream msg;
    msg << "The series has " << length_ << " samples; the Allan variance needs at least 2.";
    throw std::invalid_argument(msg.str());
  }
  StreamingAllanVariance copy = *this;
  copy.Process();
  AllanResult r;
  r.estimator = options_.estimator;
  r.rate_hz = rate_hz_;
  r.length = length_;
  for (std::size_t l = 0; l < m_.size(); ++l) {
    if (copy.terms_[l] < 1 || TermCount(options_.estimator, length_, m_[l]) < 1) continue;
    const double md = static_cast<double>(m_[l]);
    const double avar = copy.sums_[l] / (2.0 * md * md * static_cast<double>(copy.terms_[l]));
    if (!std::isfinite(avar)) {
      std::ostringstream msg;
      msg << "The Allan variance at tau = " << md / rate_hz_
          << " s overflows a double in the streamed sums (samples beyond ~1e150 in magnitude); rescale the "
             "series (e.g. other units), or read it without --stream, which scales the sums.";
      throw std::invalid_argument(msg.str());
    }
    r.m.push_back(m_[l]);
    r.tau.push_back(md / rate_hz_);
    r.avar.push_back(avar);
    r.adev.push_back(std::sqrt(avar));
    r.n.push_back(copy.terms_[l]);
  }
  return r;
}

}  // namespace vodoe::estimation
