#include "isa.h"

namespace fragkit {

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::kAvx512: return "avx512";
        case Isa::kAvx2: return "avx2";
        case Isa::kBaseline: break;
    }
    return "baseline";
}

std::vector<Isa> available_isas() {
    std::vector<Isa> out;
#if FRAGKIT_ISA_COPIES
    __builtin_cpu_init();  // may be called before the static constructors that do it
    if (__builtin_cpu_supports("x86-64-v4")) out.push_back(Isa::kAvx512);
    if (__builtin_cpu_supports("x86-64-v3")) out.push_back(Isa::kAvx2);
#endif
    out.push_back(Isa::kBaseline);
    return out;
}

Isa best_isa() { return available_isas().front(); }

}  // namespace fragkit
