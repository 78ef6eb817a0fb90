// Renders a triangle mesh (PLY or OBJ) to a PPM image with a z-buffer and flat shading: a tiny
// software rasteriser used for the pictures in docs/. Usage:
//   loft-render-mesh MESH.ply OUT.ppm [SIZE] [AZIMUTH_DEG] [ELEVATION_DEG] [UP: z|y]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "loft/io/obj.hpp"
#include "loft/io/ply.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: loft-render-mesh MESH.ply|MESH.obj OUT.ppm [SIZE] [AZ] [EL]\n");
    return 2;
  }
  try {
    const std::string in = argv[1];
    const int size = argc > 3 ? std::max(16, std::atoi(argv[3])) : 512;
    const double az = (argc > 4 ? std::atof(argv[4]) : 30) * M_PI / 180;
    const double el = (argc > 5 ? std::atof(argv[5]) : 20) * M_PI / 180;
    const bool y_up = argc > 6 && std::string(argv[6]) == "y";
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    if (in.size() > 4 && in.substr(in.size() - 4) == ".obj") {
      auto d = loft::read_obj(in);
      V = d.vertices, F = d.faces;
    } else {
      auto d = loft::read_ply(in);
      V = d.vertices, F = d.faces;
    }
    if (V.rows() == 0 || F.rows() == 0) throw loft::IoError(in, 0, "mesh has no triangles");
    // Camera: rotate by azimuth about z, then tilt by elevation; look along -z of the camera.
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(-el, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(y_up ? 0.0 : -M_PI / 2, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(az, y_up ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ()))
            .toRotationMatrix();
    Eigen::MatrixXd C = V * R.transpose();
    Eigen::Vector3d lo = C.row(0).transpose(), hi = lo;
    for (Eigen::Index i = 0; i < C.rows(); ++i)
      for (int d = 0; d < 3; ++d)
        lo(d) = std::min(lo(d), C(i, d)), hi(d) = std::max(hi(d), C(i, d));
    const double scale = 0.9 * size / std::max(hi(0) - lo(0), hi(1) - lo(1));
    const Eigen::Vector3d light = Eigen::Vector3d(-0.4, 0.5, 1).normalized();
    std::vector<double> depth(static_cast<std::size_t>(size) * size,
                              -std::numeric_limits<double>::infinity());
    std::vector<unsigned char> img(static_cast<std::size_t>(size) * size * 3, 255);
    auto px = [&](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(size / 2.0 + (p(0) - (lo(0) + hi(0)) / 2) * scale,
                             size / 2.0 - (p(1) - (lo(1) + hi(1)) / 2) * scale, p(2));
    };
    for (Eigen::Index t = 0; t < F.rows(); ++t) {
      const Eigen::Vector3d a = C.row(F(t, 0)), b = C.row(F(t, 1)), c = C.row(F(t, 2));
      Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      n.normalize();
      const bool front = n(2) > 0;  // outward normal towards the viewer
      const double shade = front ? 0.25 + 0.75 * std::max(0.0, n.dot(light)) : 0.15;
      const unsigned char col[3] = {static_cast<unsigned char>(std::lround(shade * 120)),
                                    static_cast<unsigned char>(std::lround(shade * 170)),
                                    static_cast<unsigned char>(std::lround(shade * 235))};
      const Eigen::Vector3d A = px(a), B = px(b), Cc = px(c);
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({A(0), B(0), Cc(0)}))));
      const int x1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({A(0), B(0), Cc(0)}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({A(1), B(1), Cc(1)}))));
      const int y1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({A(1), B(1), Cc(1)}))));
      const double area = (B(0) - A(0)) * (Cc(1) - A(1)) - (B(1) - A(1)) * (Cc(0) - A(0));
      if (area == 0) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double X = x + 0.5, Y = y + 0.5;
          const double w0 = ((B(0) - X) * (Cc(1) - Y) - (B(1) - Y) * (Cc(0) - X)) / area;
          const double w1 = ((Cc(0) - X) * (A(1) - Y) - (Cc(1) - Y) * (A(0) - X)) / area;
          const double w2 = 1 - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const double z = w0 * A(2) + w1 * B(2) + w2 * Cc(2);
          const std::size_t k = static_cast<std::size_t>(y) * size + x;
          if (z <= depth[k]) continue;
          depth[k] = z;
          for (int ch = 0; ch < 3; ++ch) img[3 * k + ch] = col[ch];
        }
    }
    std::ofstream out(argv[2], std::ios::binary);
    out << "P6\n" << size << ' ' << size << "\n255\n";
    out.write(reinterpret_cast<const char*>(img.data()), static_cast<std::streamsize>(img.size()));
    if (!out) throw loft::IoError(argv[2], 0, "write error");
    std::printf("%s\n", argv[2]);
  } catch (const loft::Error& e) {
    std::fprintf(stderr, "loft-render-mesh: %s\n", e.what());
    return 1;
  }
  return 0;
}
