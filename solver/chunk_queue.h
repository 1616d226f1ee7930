// The shared balls of one step, in chunks that whichever thread is free takes (step.cpp).
//
// Each thread starts with an even share of the chunks and takes its own from the front; once
// its share is used up it takes the other threads' from the back. A thread whose pair phase
// ended early so moves shared balls while a late one is still moving its own, instead of
// waiting for it at a barrier and then doing only its fixed part. Which thread takes a chunk
// never changes the result: each ball is gathered and moved on its own.
//
// Each share is one 64-bit word (front in the low half, back in the high half) on a cache line
// of its own, so an owner's takes stay in its own cache and only a thief's move the line.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "spin_barrier.h"

namespace fragkit {

class ChunkQueue {
public:
    ChunkQueue() = default;
    // A copy is an empty queue (a Simulation stays copyable); reset it before use.
    ChunkQueue(const ChunkQueue&) {}
    ChunkQueue& operator=(const ChunkQueue&) { return *this; }

    /// `chunks` chunks for `threads` threads, each with a core of its own (`spin`: a waiter
    /// spins a while before it yields) or not, and no arrivals yet. Call while no thread uses
    /// the queue (before a barrier that the threads pass before they use it).
    void reset(int threads, int chunks, bool spin) {
        if (threads != threads_) {
            shares_ = std::make_unique<Share[]>(threads);
            threads_ = threads;
        }
        arrived_.store(0, std::memory_order_relaxed);
        spins_ = spin ? kSpinsBeforeYield : 0;
        reset_shares(chunks);
    }
    /// The next round's `chunks` chunks, each thread's share whole again; the arrivals go on
    /// counting. Call after every take of the round before, and before the calling thread
    /// arrives for the next (the others take chunks only once it has arrived).
    void reset_shares(int chunks) {
        auto cut = [&](int t) {
            return static_cast<std::uint64_t>(static_cast<long>(chunks) * t / threads_);
        };
        for (int t = 0; t < threads_; ++t)
            shares_[t].span.store(cut(t) | cut(t + 1) << 32, std::memory_order_relaxed);
    }

    /// The calling thread's part of what this round's chunks need is written (release: a
    /// thread that wait_arrivals returned to sees it). Once a round: a thread may arrive for
    /// the next round while another still waits for this one's arrivals, so they are counted
    /// from the reset, never cleared between rounds.
    void arrive() { arrived_.fetch_add(1, std::memory_order_release); }
    /// Returns once every thread has arrived for `rounds` rounds since the reset.
    void wait_arrivals(long rounds) const {
        const long all = rounds * threads_;
        spin_until([&] { return arrived_.load(std::memory_order_acquire) >= all; }, spins_);
    }

    /// A chunk for thread t: the front of its own share, else the back of another thread's;
    /// -1 once every chunk is taken.
    int next(int t) {
        if (const int k = take(shares_[t], true); k >= 0) return k;
        for (int v = 1; v < threads_; ++v)
            if (const int k = take(shares_[(t + v) % threads_], false); k >= 0) return k;
        return -1;
    }

private:
    struct alignas(64) Share {
        std::atomic<std::uint64_t> span{0};
    };
    static int take(Share& s, bool front) {
        std::uint64_t span = s.span.load(std::memory_order_relaxed);
        for (;;) {
            const std::uint64_t lo = span & 0xffffffffu, hi = span >> 32;
            if (lo >= hi) return -1;
            const std::uint64_t rest = front ? (lo + 1) | hi << 32 : lo | (hi - 1) << 32;
            // Relaxed: what a chunk holds is fixed before the step, so a take only has to be
            // unique, and the compare-exchange makes it so.
            if (s.span.compare_exchange_weak(span, rest, std::memory_order_relaxed))
                return static_cast<int>(front ? lo : hi - 1);
        }
    }
    std::unique_ptr<Share[]> shares_;
    int threads_ = 0;
    int spins_ = 0;
    alignas(64) std::atomic<long> arrived_{0};
};

}  // namespace fragkit
