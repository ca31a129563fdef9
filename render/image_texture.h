// An RGBA8 texture of a picture the CPU makes now and then (the studio's latent scatter),
// drawn at its own size (nearest filtering). Made at the first update, which needs a current
// GL context, as does the destructor once it exists.
#pragma once
#include <cstdint>
#include <vector>

namespace lw::render {

class ImageTexture {
 public:
  ImageTexture() = default;
  ~ImageTexture();
  ImageTexture(const ImageTexture&) = delete;
  ImageTexture& operator=(const ImageTexture&) = delete;
  // Replaces the picture: width x height pixels, top row first, R in the low byte.
  void update(int width, int height, const std::vector<std::uint32_t>& rgba);
  unsigned id() const { return id_; }  // 0 before the first update

 private:
  unsigned id_ = 0;
};

}  // namespace lw::render
