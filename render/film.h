// Crack-growth films of a saved run (`fragkit animate`): frames from the start of loading to
// the end, each the crack image at that instant beside the load curve with the instant marked,
// encoded by Debian's ffmpeg into H.264 MP4 or a GIF.
#pragma once

#include <functional>
#include <string>

#include "render/render.h"

namespace fragkit {

struct FilmOptions {
    double fps = 30;
    double seconds = 10;              ///< the film's length; frames = fps x seconds
    std::string view = "axial";       ///< axial | oblique
    std::string color = "fragment";   ///< fragment | damage
    /// How the frames are spread over the run: "time" evenly in time (the run's own pace: the
    /// split at the peak passes in a few frames); "breaks" half the film evenly in time and half
    /// evenly in bonds broken, so that the failure gets the frames it needs to be seen.
    std::string pace = "breaks";
    int width = 1280, height = 720;   ///< even: H.264's 4:2:0 colour needs it
};

/// The instants of the frames from the start snapshot to the last sample of the run [s],
/// spread as FilmOptions::pace says.
std::vector<double> film_times(const History& h, int frames, const std::string& pace = "time");

/// Render every frame in order and hand each to `frame` (index, count, image).
void render_film(const History& h, const FilmOptions& o,
                 const std::function<void(int, int, const Image&)>& frame);

/// Render the film and encode it with ffmpeg: H.264 MP4 for a .mp4 path, a GIF (its own
/// palette) for .gif. `progress` is called after each frame. Throws std::runtime_error when
/// ffmpeg is missing or fails, naming the command.
void write_film(const History& h, const std::string& path, const FilmOptions& o,
                const std::function<void(int, int)>& progress = {});

}  // namespace fragkit
