// How one phase of a step is split among the threads, following their measured speeds.
//
// Each thread takes a contiguous share of the phase's items, cut at fractions of the count.
// A static even split assumes every core runs at the same pace, and on a shared machine they
// do not: on the 2-core VM of bench/README.md one thread ran 25-70% slower than the other for
// seconds at a time (which one varied), and the fast one waited at the barrier for it. So each
// thread's busy time is summed, and every so often the cuts are moved so that each thread's
// share is proportional to the work it got through per second.
//
// The split decides only who computes what, never the result: step.cpp forms every sum in an
// order that does not depend on it (bitwise the same state for any split and thread count).
#pragma once

#include <utility>
#include <vector>

namespace fragkit {

class WorkSplit {
public:
    /// An even split among `threads`.
    void reset(int threads);
    /// A given split: thread t takes fractions[t] of the items (the fractions are normalised).
    void set(const std::vector<double>& fractions);
    int threads() const { return static_cast<int>(cut_.size()) - 1; }

    /// Thread t's items [first, second) of `count`. The shares are contiguous, in thread
    /// order, and together cover [0, count).
    std::pair<int, int> share(int count, int t) const {
        return {at(count, t), at(count, t + 1)};
    }
    /// Thread t worked `seconds` on its share.
    void add_busy(int t, double seconds) { busy_[t] += seconds; }

    /// Move the cuts toward shares proportional to each thread's measured speed (its share over
    /// its busy time since the last call), halfway, each share kept within [1/2, 2] of the even
    /// one; then forget the busy times. Returns whether the cuts moved (by more than kMinMove
    /// of the items: smaller moves are noise, and each move costs its caller some work).
    bool rebalance();

    /// The fraction of the items thread t takes.
    double fraction(int t) const { return cut_[t + 1] - cut_[t]; }

    static constexpr double kMinMove = 0.005;

private:
    int at(int count, int k) const {
        if (k <= 0) return 0;
        if (k >= threads()) return count;
        return static_cast<int>(static_cast<double>(count) * cut_[k]);
    }
    std::vector<double> cut_{0.0, 1.0};  ///< threads + 1 increasing fractions, from 0 to 1
    std::vector<double> busy_{0.0};      ///< per thread, since the last rebalance [s]
};

}  // namespace fragkit
