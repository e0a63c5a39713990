#pragma once
// The passes over candidate pairs: their order (SiftOptions::order) and the loop of the sorted
// orders with its progress, shared by the sifters. Internal to the sampling library.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sift_common.hpp"
#include "stipple/sampling/random.hpp"

namespace stipple::sift_detail {

constexpr double kSweepStrip = 32;  // height of a sweep strip, in largest radii

struct PairKey {
  std::uint32_t u, v;
  double key;
};

// Orders one pass's pairs (options.order): shortest first, swept in x within horizontal
// strips of `strip` (one strip after the other: a sweep over the whole height jumps across
// the domain from one pair to the next, a cache miss for every vertex it touches; a strip
// keeps the front, and so the density, the same), or at random.
inline void order_pairs(std::vector<PairKey>& pairs, std::span<const Sample> samples,
                        const SiftOptions& options, double strip, double width, std::size_t pass) {
  auto by_key = [](const PairKey& a, const PairKey& b) {
    if (a.key != b.key) return a.key < b.key;
    if (a.u != b.u) return a.u < b.u;
    return a.v < b.v;
  };
  switch (options.order) {
    case PairOrder::shortest_first:
      for (PairKey& p : pairs) {
        const double dx = samples[p.u].x - samples[p.v].x;
        const double dy = samples[p.u].y - samples[p.v].y;
        p.key = dx * dx + dy * dy;
      }
      std::sort(pairs.begin(), pairs.end(), by_key);
      break;
    case PairOrder::sweep: {
      const double span = 2 * width + 1;
      for (PairKey& p : pairs) {
        const Sample& a = samples[p.u];
        const Sample& b = samples[p.v];
        p.key = std::floor(0.5 * (a.y + b.y) / strip) * span + (a.x + b.x);
      }
      std::sort(pairs.begin(), pairs.end(), by_key);
      break;
    }
    case PairOrder::random: {
      // Sorted first, so that the permutation does not depend on the triangulation's
      // internal order.
      for (PairKey& p : pairs) p.key = 0;
      std::sort(pairs.begin(), pairs.end(), by_key);
      Rng shuffle = Rng::derive(options.seed, 1000 + pass);
      for (std::size_t i = pairs.size(); i > 1; --i) {
        std::swap(pairs[i - 1], pairs[shuffle.below(i)]);
      }
      break;
    }
  }
}

// Progress of the passes. Passes shrink geometrically, so the first is most of the work: pass
// k at fraction f of its work reports 1 - (1 - f) / k^2, never less than before, and below 1
// until the sifter reports 1 at the end.
class PassProgress {
 public:
  explicit PassProgress(const ProgressCallback& callback) : callback_(&callback) {}
  bool enabled() const { return bool(*callback_); }
  void report(double pass_fraction, std::size_t passes) {
    const double f = 1.0 - (1.0 - pass_fraction) / double(passes * passes);
    reported_ = std::max(reported_, std::min(0.99, f));
    (*callback_)(reported_);
  }
  // Continues from where `other` (a copy that reported meanwhile) got to.
  void raise_to(const PassProgress& other) { reported_ = std::max(reported_, other.reported_); }

 private:
  const ProgressCallback* callback_;
  double reported_ = 0;
};

// The passes of the sorted pair orders: collect(dirty, pairs) lists the pairs with a dirty
// end, they are ordered (SiftOptions::order), and every pair whose ends are both alive(u) is
// tried, until a pass finds no pair. try_pair(u, v, dirty) returns the Outcome and marks in
// dirty the samples the next pass visits; samples() is the current sample array (it grows as
// replacements are made, and dirty with it).
template <class Collect, class Samples, class Alive, class TryPair>
void sorted_passes(const SiftOptions& options, double strip, double width, std::size_t samples_in,
                   SiftStats& stats, Collect&& collect, Samples&& samples, Alive&& alive,
                   TryPair&& try_pair) {
  std::vector<std::uint8_t> dirty(samples_in, 1);
  std::vector<PairKey> pairs;
  PassProgress progress(options.progress);
  while (true) {
    collect(dirty, pairs);
    if (pairs.empty()) break;
    ++stats.passes;
    order_pairs(pairs, samples(), options, strip, width, stats.passes);
    std::fill(dirty.begin(), dirty.end(), 0);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const PairKey& pair = pairs[i];
      if (!alive(pair.u) || !alive(pair.v)) continue;
      ++stats.pairs_tried;
      switch (try_pair(pair.u, pair.v, dirty)) {
        case Outcome::kept:
          break;
        case Outcome::replaced:
          ++stats.pairs_replaced;
          break;
        case Outcome::removed:
          ++stats.pairs_removed;
          break;
      }
      if (progress.enabled() && (i & 4095) == 0) {
        progress.report(double(i) / double(pairs.size()), stats.passes);
      }
    }
    dirty.resize(samples().size(), 0);
  }
}

// The end of a sifter's run: the surviving samples in index order (the input's survivors in
// input order, then the new points in the order they were made), the final count, and the
// last progress report. samples[i] for i < size, alive[i] nonzero for a survivor.
template <class Samples, class Alive>
std::vector<Sample> survivors(const Samples& samples, std::size_t size, const Alive& alive,
                              const SiftOptions& options, SiftStats& stats, std::size_t expected) {
  std::vector<Sample> out;
  out.reserve(expected);
  for (std::size_t i = 0; i < size; ++i) {
    if (alive[i]) out.push_back(samples[i]);
  }
  stats.points_out = out.size();
  // Sifting only ever removes points: each replacement turns two into one.
  CHECK_LE(stats.points_out, stats.points_in);
  if (options.progress) options.progress(1.0);
  return out;
}

}  // namespace stipple::sift_detail
