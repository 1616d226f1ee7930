#include "work_split.h"

#include <algorithm>
#include <cmath>

namespace fragkit {

void WorkSplit::reset(int threads) {
    threads = std::max(threads, 1);
    cut_.resize(threads + 1);
    for (int k = 0; k <= threads; ++k) cut_[k] = static_cast<double>(k) / threads;
    busy_.assign(threads, 0.0);
}

void WorkSplit::set(const std::vector<double>& fractions) {
    reset(static_cast<int>(fractions.size()));
    double sum = 0.0;
    for (double f : fractions) sum += std::max(f, 0.0);
    if (!(sum > 0.0)) return;
    double c = 0.0;
    for (std::size_t t = 0; t + 1 < fractions.size(); ++t) {
        c += std::max(fractions[t], 0.0) / sum;
        cut_[t + 1] = c;
    }
}

bool WorkSplit::rebalance() {
    const int n = threads();
    std::vector<double> target(n);
    double total = 0.0;
    bool measured = n > 1;
    for (int t = 0; t < n; ++t) {
        // Items per second; a thread that did not work (or whose clock did not move) leaves
        // the split as it is.
        measured = measured && busy_[t] > 0.0 && fraction(t) > 0.0;
        target[t] = measured ? fraction(t) / busy_[t] : 0.0;
        total += target[t];
    }
    std::fill(busy_.begin(), busy_.end(), 0.0);
    if (!measured || !(total > 0.0) || !std::isfinite(total)) return false;
    // Halfway toward the measured speeds (the fractions sum to 1), then mixed with the even
    // split just enough to keep every share within [1/2, 2] of the even one.
    const double even = 1.0 / n, lo = 0.5 * even, hi = 2.0 * even;
    double mix = 0.0;
    for (int t = 0; t < n; ++t) {
        target[t] = 0.5 * (fraction(t) + target[t] / total);
        if (target[t] < lo) mix = std::max(mix, (lo - target[t]) / (even - target[t]));
        if (target[t] > hi) mix = std::max(mix, (target[t] - hi) / (target[t] - even));
    }
    double sum = 0.0;
    for (int t = 0; t < n; ++t) {
        target[t] = (1.0 - mix) * target[t] + mix * even;
        sum += target[t];
    }
    double moved = 0.0, c = 0.0;
    std::vector<double> cut(n + 1, 0.0);
    for (int t = 0; t < n; ++t) {
        c += target[t] / sum;
        cut[t + 1] = c;
        moved = std::max(moved, std::abs(cut[t + 1] - cut_[t + 1]));
    }
    cut[n] = 1.0;
    if (moved <= kMinMove) return false;
    cut_ = cut;
    return true;
}

}  // namespace fragkit
