#pragma once
// Frame files and their assembly into an animation by ffmpeg (if installed).
#include <filesystem>
#include <string>

namespace vbi::render {

/// DIR/frames/CASE/frame_NNNNN.png (index >= 0, five digits, zero-padded).
std::filesystem::path frame_path(const std::filesystem::path& dir, const std::string& case_name,
                                 int index);

struct AnimationResult {
  bool made = false;   ///< true if the MP4 (and the preview, if asked) were written
  std::string notice;  ///< one line for the user when made == false, else empty
};

/// Assembles frames_dir/frame_NNNNN.png into an H.264 MP4 (libx264, yuv420p, even
/// dimensions) at `fps` and, unless `preview` is empty, a small looping animated
/// preview (.webp or .gif, chosen by extension, at most 480 px wide and 10 fps).
/// ffmpeg is spawned without a shell; outputs are written atomically. Without
/// ffmpeg on PATH, or if it fails, nothing is thrown: made = false with a notice,
/// and the frames stay. Throws vbi::InputError for a bad fps or preview extension.
AnimationResult assemble_animation(const std::filesystem::path& frames_dir, double fps,
                                   const std::filesystem::path& mp4,
                                   const std::filesystem::path& preview);

/// Full path of an executable found in an absolute PATH entry, or empty. Empty and
/// relative entries (the current folder) are skipped.
std::filesystem::path find_on_path(const std::string& program);

/// How a path is handed to ffmpeg: absolute, with the "file:" protocol prefix; when
/// `pattern` (an image2 input ending in frame_%05d.png), every other '%' is doubled.
std::string ffmpeg_path_argument(const std::filesystem::path& path, bool pattern);

}  // namespace vbi::render
