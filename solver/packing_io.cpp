#include "packing_io.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace fragkit {

BallList read_ball_list(const std::string& path, AxisMap axes) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the ball list");
    BallList out;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream fields(line);
        double v[4];
        int got = 0;
        while (got < 4 && fields >> v[got]) ++got;
        if (got == 0 && fields.eof()) continue;  // blank or comment-only line
        const std::string where = path + ":" + std::to_string(number) + ": ";
        if (got < 4)
            throw InputError(where + "expected 4 numbers 'x y z r' [m], found " +
                             std::to_string(got));
        std::string extra;
        if (fields >> extra) throw InputError(where + "unexpected text after 'x y z r': " + extra);
        if (!(v[3] > 0.0) || !std::isfinite(v[3]))
            throw InputError(where + "the radius must be positive, got " + std::to_string(v[3]));
        for (int d = 0; d < 3; ++d)
            if (!std::isfinite(v[d])) throw InputError(where + "non-finite coordinate");
        const Vec3 x = axes == AxisMap::YToZ ? Vec3(v[0], -v[2], v[1]) : Vec3(v[0], v[1], v[2]);
        out.centres.push_back(x);
        out.radii.push_back(v[3]);
    }
    if (out.centres.empty()) throw InputError(path + ": no balls in the file");
    return out;
}

void write_ball_list(const std::string& path, const BallList& balls, const std::string& header) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw InputError(path + ": cannot write the ball list");
    std::istringstream lines(header);
    std::string line;
    while (std::getline(lines, line)) std::fprintf(f, "# %s\n", line.c_str());
    std::fprintf(f, "# x y z r [m]\n");
    for (std::size_t k = 0; k < balls.centres.size(); ++k) {
        const Vec3& x = balls.centres[k];
        std::fprintf(f, "%.17g %.17g %.17g %.17g\n", x.x(), x.y(), x.z(), balls.radii[k]);
    }
    if (std::fclose(f) != 0) throw InputError(path + ": write failed");
}

}  // namespace fragkit
