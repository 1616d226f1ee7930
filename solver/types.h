// Basic vocabulary types shared by every fragkit module.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

namespace fragkit {

using Vec3 = Eigen::Vector3d;
inline constexpr double kPi = std::numbers::pi;

}  // namespace fragkit

// Programmer invariants (error channel (a) of style.md). FRAGKIT_ASSERT is always on: the
// checks guarded by it are cheap and outside inner loops. FRAGKIT_VALIDATE guards expensive
// whole-array checks and is compiled only with -DFRAGKIT_VALIDATE=ON.
#define FRAGKIT_ASSERT(cond)                                                              \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            std::fprintf(stderr, "fragkit: internal error: %s (%s:%d)\n", #cond, __FILE__, \
                         __LINE__);                                                       \
            std::abort();                                                                 \
        }                                                                                 \
    } while (0)

#ifdef FRAGKIT_VALIDATE
#define FRAGKIT_VALIDATE_CHECK(cond) FRAGKIT_ASSERT(cond)
#else
#define FRAGKIT_VALIDATE_CHECK(cond) ((void)0)
#endif
