#pragma once
// Draws one frame of a simulation: the bridge with its deformation amplified and
// coloured, the vehicles with their own motion, the sky, the water and the text.
//
// Frames are drawn after the solve, from the states the run stored at the frame cadence
// (media::render_outputs does this, one Renderer per worker thread). Typical use:
//   double amp = settings.amplification > 0 ? settings.amplification
//                : automatic_amplification(model, max_abs_displacement_over_run);
//   Renderer r(model, deck, settings, amp);
//   r.set_deck_colour_range(max over frames of r.largest_deck_deflection(u));
//   AnimationEncoder video(settings.fps, settings.width, settings.height, mp4, preview);
//   for every frame k, in order:
//     Image img = r.render(frame_k);
//     write_png(frame_path(out, case_name, k), img);
//     video.add(img);
//   video.finish();   // or assemble_animation(out / "frames" / case_name, ...) afterwards
// Side by side (original | reinforced): two Renderers with the same amplification
// and colour range, side_by_side(a.render(fa), b.render(fb)) per frame.
#include <Eigen/Core>
#include <memory>

#include "vbi/fem/deck.h"
#include "vbi/fem/model.h"
#include "vbi/render/engine.h"
#include "vbi/render/frame_state.h"
#include "vbi/render/image.h"
#include "vbi/render/settings.h"

namespace vbi::render {

/// Deformation scale so that the largest amplified displacement is clearly visible:
/// about 5 % of the main span (the longest gap between supports along X, else the
/// model's largest extent), rounded down to 1, 2 or 5 x 10^k. Returns 1 when the
/// displacement is zero or not finite. max_abs_displacement_m >= 0.
double automatic_amplification(const fem::Model& model, double max_abs_displacement_m);

/// Longest distance along X between consecutive supported node positions (m), or
/// the model's largest bounding-box extent when fewer than two support stations exist.
double characteristic_span(const fem::Model& model);

class Renderer {
 public:
  /// Copies what it needs from model and deck. `amplification` is the resolved
  /// factor (> 0), used for the bridge and the vehicle motion alike. Throws
  /// vbi::InputError for bad settings or an unknown backend. With a `pool` (which must
  /// outlive the renderer) the engines come from it and go back to it on destruction.
  Renderer(const fem::Model& model, const fem::Deck& deck, RenderSettings settings,
           double amplification, EnginePool* pool = nullptr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// draw() then read_back(). Throws vbi::InputError if the displacement vector
  /// has the wrong size or a vehicle frame is incomplete.
  Image render(const FrameState& frame);
  /// Builds the frame's geometry and draws it (no read-back), for timing.
  void draw(const FrameState& frame);
  /// render() in two halves: submit() builds the frame and starts drawing it, collect()
  /// waits for the picture and returns it. Between them the caller may build and submit
  /// another renderer's frame, which llvmpipe's rasteriser threads then draw while this
  /// one's is read back (the side-by-side panels, the inset). Each submit() is followed
  /// by one collect() before the next submit().
  void submit(const FrameState& frame);
  Image collect();
  Image read_back();
  /// The geometry and overlays render() would draw, without drawing them.
  DrawList build(const FrameState& frame);

  /// m, largest |vertical displacement| over the drawn deck surface for a full DOF
  /// vector (unamplified); take the maximum over a run for set_deck_colour_range().
  double largest_deck_deflection(const Eigen::VectorXd& bridge_displacement) const;
  /// m, the colour bar spans [-range, +range] from now on (> 0).
  void set_deck_colour_range(double range_m);
  /// m, 0 until set or taken from the first frame.
  double deck_colour_range() const;
  double amplification() const;
  const RenderSettings& settings() const;
  const Engine& engine() const;

 private:
  /// build() into `list`, reusing its storage.
  void build_into(const FrameState& frame, DrawList& list);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vbi::render
