// Equirectangular panorama rendering of a WorldModel: per column one 2D ray against walls and objects,
// per row the elevation decides whether that column's wall, an object face, the floor or the ceiling is
// seen. Surfaces are procedurally textured (concrete walls, asphalt floor, lamps on the ceiling, cars with
// windows, lights, plates and wheels, corrugated containers), lit by distance and face orientation.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "nifti_sim/world_model.h"

namespace nifti_sim {
namespace {

constexpr double kFarWall = 200.0;

std::uint32_t hash3(std::int64_t a, std::int64_t b, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ULL ^
                    (static_cast<std::uint64_t>(b) + 0x632BE59BD9B4E019ULL) * 0xC2B2AE3D27D4EB4FULL ^
                    (static_cast<std::uint64_t>(seed) << 17);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  return static_cast<std::uint32_t>(h >> 32);
}

double unit(std::uint32_t h) { return (h & 0xFFFFFF) / double(0x1000000); }

// Smooth value noise in [0, 1) at unit lattice spacing.
double valueNoise(double u, double v, std::uint32_t seed) {
  const double fu = std::floor(u), fv = std::floor(v);
  const auto iu = static_cast<std::int64_t>(fu), iv = static_cast<std::int64_t>(fv);
  double tu = u - fu, tv = v - fv;
  tu = tu * tu * (3 - 2 * tu);
  tv = tv * tv * (3 - 2 * tv);
  const double a = unit(hash3(iu, iv, seed)), b = unit(hash3(iu + 1, iv, seed));
  const double c = unit(hash3(iu, iv + 1, seed)), d = unit(hash3(iu + 1, iv + 1, seed));
  return (a + (b - a) * tu) + ((c + (d - c) * tu) - (a + (b - a) * tu)) * tv;
}

Rgb grey(float level) { return {level, level, level}; }
Rgb scaled(const Rgb& c, double f) {
  return {static_cast<float>(c.r * f), static_cast<float>(c.g * f), static_cast<float>(c.b * f)};
}

struct Texel {
  bool opaque = false;
  Rgb color;
};
Texel solid(const Rgb& c) { return {true, c}; }
const Texel kTransparent{};

bool in(double v, double lo, double hi) { return v >= lo && v <= hi; }

// Car body profile, scaled to the box: wheels, sill, belt line, cabin narrowing towards the roof.
Texel carRearOrFront(const ObjectBox& box, bool rear, double u, double z) {
  const double w = box.width, k = box.height / 1.5;
  const double z_sill = 0.30 * k, z_belt = 0.95 * k;
  const Rgb& paint = box.color;
  if (z < z_sill + 0.04 * k) {
    if (in(u, 0.07 * w, 0.25 * w) || in(u, 0.75 * w, 0.93 * w)) return solid(grey(22));  // tyres
    if (z < z_sill) return solid(grey(30));  // shadow under the body
  }
  if (z <= z_belt) {
    if (z < z_sill + 0.12 * k) return solid(grey(rear ? 95 : 80));  // bumper
    if (rear) {
      if (in(z, 0.45 * k, 0.57 * k) && in(u, 0.36 * w, 0.64 * w)) {  // number plate with glyphs
        const int glyph = static_cast<int>((u - 0.36 * w) / (0.28 * w) * 9.0);
        const bool ink = in(z, 0.475 * k, 0.545 * k) && glyph % 2 == 1;
        return solid(ink ? grey(25) : Rgb{235, 235, 225});
      }
      if (in(z, 0.66 * k, 0.87 * k) && (in(u, 0.03 * w, 0.23 * w) || in(u, 0.77 * w, 0.97 * w))) {
        if (!in(z, 0.68 * k, 0.85 * k) || !(in(u, 0.04 * w, 0.22 * w) || in(u, 0.78 * w, 0.96 * w))) {
          return solid(grey(20));  // light housing
        }
        if (in(z, 0.68 * k, 0.73 * k)) return solid(Rgb{245, 160, 40});  // indicator
        return solid(in(z, 0.76 * k, 0.79 * k) ? Rgb{250, 250, 250} : Rgb{255, 35, 45});  // tail + reverse light
      }
      if (std::fabs(z - 0.88 * k) < 0.012 * k) return solid(scaled(paint, 0.55));  // boot lid gap
    } else {
      if (in(z, 0.64 * k, 0.78 * k) && (in(u, 0.05 * w, 0.24 * w) || in(u, 0.76 * w, 0.95 * w))) {
        return solid(Rgb{240, 240, 215});  // headlights
      }
      if (in(z, 0.45 * k, 0.62 * k) && in(u, 0.30 * w, 0.70 * w)) {  // grille
        const bool bar = static_cast<int>((z - 0.45 * k) / (0.034 * k)) % 2 == 0;
        return solid(grey(bar ? 70 : 28));
      }
      if (in(z, 0.33 * k, 0.43 * k) && in(u, 0.38 * w, 0.62 * w)) return solid(Rgb{235, 235, 225});
    }
    return solid(paint);
  }
  // Cabin: narrower towards the roof; beyond its outline the ray passes the car.
  const double rise = (z - z_belt) / (box.height - z_belt);
  const double inset = (0.08 + 0.12 * rise) * w;
  if (u < inset || u > w - inset) return kTransparent;
  const double pillar = 0.07 * w;
  if (u < inset + pillar || u > w - inset - pillar || rise > 0.9 || rise < 0.06) return solid(paint);
  const double sheen = 0.8 + 0.4 * rise;
  return solid(Rgb{static_cast<float>(38 * sheen), static_cast<float>(46 * sheen), static_cast<float>(58 * sheen)});
}

// `f` is the distance from the car's front along its length.
Texel carSide(const ObjectBox& box, double f, double z) {
  const double l = box.length, k = box.height / 1.5;
  const double z_sill = 0.30 * k, z_belt = 0.95 * k, wheel_r = 0.32 * k, wheel_z = 0.33 * k;
  const Rgb& paint = box.color;
  for (double wheel_f : {0.18 * l, 0.80 * l}) {
    const double r = std::hypot(f - wheel_f, z - wheel_z);
    if (r < 0.15 * k) return solid(grey(150));  // hub cap
    if (r < wheel_r) return solid(grey(22));     // tyre
    if (r < wheel_r + 0.04 * k && z > wheel_z) return solid(grey(35));  // wheel arch
  }
  if (z < z_sill) return solid(grey(30));
  if (z <= z_belt) {
    if (std::fabs(f - 0.42 * l) < 0.01 || std::fabs(f - 0.64 * l) < 0.01) return solid(scaled(paint, 0.5));
    if (in(z, 0.74 * k, 0.78 * k) && (in(f, 0.46 * l, 0.50 * l) || in(f, 0.68 * l, 0.72 * l))) {
      return solid(grey(170));  // door handles
    }
    if (f < 0.03 * l && in(z, 0.62 * k, 0.76 * k)) return solid(Rgb{235, 235, 210});
    if (f > 0.97 * l && in(z, 0.66 * k, 0.84 * k)) return solid(Rgb{210, 25, 25});
    return solid(paint);
  }
  const double rise = (z - z_belt) / (box.height - z_belt);
  const double front = (0.28 + 0.14 * rise) * l, back = (0.88 - 0.08 * rise) * l;
  if (f < front || f > back) return kTransparent;
  if (rise > 0.9 || rise < 0.06 || f < front + 0.04 * l || f > back - 0.04 * l || std::fabs(f - 0.57 * l) < 0.03 * l) {
    return solid(paint);
  }
  return solid(Rgb{40, 48, 60});
}

Texel container(const ObjectBox& box, int face, double u, double z) {
  const double w = (face == 0 || face == 1) ? box.width : box.length;
  const double ribs = 0.82 + 0.18 * std::sin(2.0 * M_PI * u / 0.28);
  double f = ribs * (0.9 + 0.2 * valueNoise(u * 1.5, z * 1.5, box.texture_seed));
  if (z < 0.12 || z > box.height - 0.12 || u < 0.1 || u > w - 0.1) f = 0.6;  // frame rails and corner posts
  if (face == 1) {  // doors with lock bars
    if (std::fabs(u - 0.5 * w) < 0.015) return solid(grey(25));
    for (double bar : {0.22, 0.40, 0.60, 0.78}) {
      if (std::fabs(u - bar * w) < 0.025 && in(z, 0.15, box.height - 0.15)) return solid(grey(140));
    }
  }
  return solid(scaled(box.color, f));
}

Texel objectTexel(const ObjectBox& box, int face, double u, double z) {
  switch (box.object_class) {
    case ObjectClass::kCar:
      if (face == 0 || face == 1) return carRearOrFront(box, face == 1, u, z);
      return carSide(box, face == 2 ? u : box.length - u, z);
    case ObjectClass::kContainer:
      return container(box, face, u, z);
    default:
      return solid(scaled(box.color, 0.85 + 0.3 * valueNoise(u * 4, z * 4, box.texture_seed)));
  }
}

Rgb wallTexel(double u, double z, int side) {
  double level = 120 + 40 * valueNoise(u * 2.0, z * 2.0, 11) + 18 * valueNoise(u * 9.0, z * 9.0, 12);
  if (std::fmod(std::fabs(u), 2.5) < 0.04) level *= 0.6;  // panel joints
  if (z < 0.25) level *= 0.7;                             // dirt line along the floor
  if (side == 0) level *= 0.88;
  return grey(static_cast<float>(level));
}

Rgb floorTexel(double x, double y) {
  const double level = 62 + 26 * valueNoise(x * 1.3, y * 1.3, 21) + 14 * valueNoise(x * 7.0, y * 7.0, 22);
  return {static_cast<float>(level), static_cast<float>(level * 0.98), static_cast<float>(level * 0.95)};
}

Rgb ceilingTexel(double x, double y) {
  const double lx = std::fmod(std::fabs(x), 6.0), ly = std::fmod(std::fabs(y), 6.0);
  if (std::hypot(lx - 3.0, ly - 3.0) < 0.35) return Rgb{255, 250, 225};  // lamps
  return grey(static_cast<float>(85 + 25 * valueNoise(x, y, 31)));
}

double distanceLight(double d) { return 0.45 + 0.55 / (1.0 + (d / 18.0) * (d / 18.0)); }

double faceLight(const ObjectBox& box, int face) {
  static const double kNormalAngle[4] = {0.0, M_PI, M_PI / 2, -M_PI / 2};
  const double n = box.yaw + kNormalAngle[std::max(0, std::min(face, 3))];
  return 0.8 + 0.2 * std::cos(n - 0.7);
}

Rgb objectTint(const ObjectBox& box) {
  // A few percent of per-object variation so that two red cars never share exact pixel values.
  const double f = 0.92 + 0.16 * unit(hash3(box.texture_seed, 7, 3));
  return scaled(box.color, f);
}

}  // namespace

std::vector<std::uint8_t> WorldModel::renderPanorama(double x, double y, double yaw,
                                                     const std::vector<double>& azimuths,
                                                     const std::vector<double>& elevations,
                                                     const PanoramaSettings& settings) const {
  const size_t width = azimuths.size(), height = elevations.size();
  std::vector<std::uint8_t> image(width * height * 3);
  std::vector<double> tan_el(height);
  for (size_t r = 0; r < height; ++r) tan_el[r] = std::tan(elevations[r]);

  std::vector<ObjectBox> tinted(objects_);
  for (auto& box : tinted) box.color = objectTint(box);

  struct ObjectHit {
    RayHit hit;
    const ObjectBox* box;
  };
  std::vector<ObjectHit> hits;
  const double cam_h = settings.camera_height, wall_h = settings.wall_height;

  double gx, gy;  // the camera in grid coordinates
  toGrid(x, y, &gx, &gy);
  for (size_t c = 0; c < width; ++c) {
    const double a = yaw + azimuths[c];
    const double dx = std::cos(a), dy = std::sin(a);
    const double gdx = origin_cos_ * dx + origin_sin_ * dy, gdy = -origin_sin_ * dx + origin_cos_ * dy;
    const RayHit wall = castWallRay(gx, gy, gdx, gdy, kFarWall);
    hits.clear();
    for (const auto& box : tinted) {
      RayHit h = intersectBox(box, x, y, dx, dy);
      if (h.distance > 0.0 && h.distance < wall.distance) hits.push_back({h, &box});
    }
    std::sort(hits.begin(), hits.end(),
              [](const ObjectHit& p, const ObjectHit& q) { return p.hit.distance < q.hit.distance; });

    for (size_t r = 0; r < height; ++r) {
      const double t = tan_el[r];
      Rgb color;
      double distance;
      bool done = false;
      for (const auto& oh : hits) {
        const double z = cam_h + oh.hit.distance * t;
        if (z < 0.0) break;  // the floor is reached before this (and every farther) object
        if (z > oh.box->height) continue;
        const Texel texel = objectTexel(*oh.box, oh.hit.face, oh.hit.face_coordinate, z);
        if (!texel.opaque) continue;
        color = scaled(texel.color, faceLight(*oh.box, oh.hit.face));
        distance = oh.hit.distance;
        done = true;
        break;
      }
      if (!done) {
        const double z_wall = cam_h + wall.distance * t;
        if (std::isfinite(wall.distance) && z_wall >= 0.0 && z_wall <= wall_h) {
          color = wallTexel(wall.face_coordinate, z_wall, wall.face);
          distance = wall.distance;
        } else if (t > 0.0) {
          distance = (wall_h - cam_h) / t;
          color = ceilingTexel(x + distance * dx, y + distance * dy);
        } else {
          distance = t < 0.0 ? cam_h / -t : kFarWall;
          color = floorTexel(x + distance * dx, y + distance * dy);
        }
      }
      const double light = settings.light_gain * distanceLight(distance);
      const std::uint32_t h = hash3(static_cast<std::int64_t>(r * width + c), settings.frame_seed, 99);
      // Approximately Gaussian sensor noise: sum of three uniforms (variance 1/4), scaled to std-dev 1.
      const double noise =
          settings.pixel_noise * 2.0 * (unit(h) + unit(h * 2654435761u) + unit(h * 40503u + 1) - 1.5);
      std::uint8_t* px = &image[(r * width + c) * 3];
      const float channels[3] = {color.r, color.g, color.b};
      for (int ch = 0; ch < 3; ++ch) {
        const double v = channels[ch] * light + noise;
        px[ch] = static_cast<std::uint8_t>(std::max(0.0, std::min(255.0, v)));
      }
    }
  }
  return image;
}

}  // namespace nifti_sim
