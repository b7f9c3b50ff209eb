// Equirectangular panorama rendering of a WorldModel: per column one 2D ray against walls and objects,
// per row the elevation decides whether that column's wall, an object face, the floor or the ceiling is
// seen. Surfaces are procedurally textured (concrete walls, asphalt floor with contact shadows, lamps on the
// ceiling, corrugated containers), lit by distance and face orientation. Cars differ per object (their
// texture seed): saloon, hatchback, SUV or van cabins, shaded and glossy paint, dark or reflecting glass,
// several tail-light layouts, plate, bumper, dirt (CarStyle).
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

double smoothstep(double lo, double hi, double v) {
  const double t = std::max(0.0, std::min(1.0, (v - lo) / (hi - lo)));
  return t * t * (3 - 2 * t);
}
Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {static_cast<float>(a.r + (b.r - a.r) * t), static_cast<float>(a.g + (b.g - a.g) * t),
          static_cast<float>(a.b + (b.b - a.b) * t)};
}

// The look of one car, drawn deterministically from its texture seed (the simulator derives it from the
// object id): body style (saloon, hatchback, SUV, van), the shape of the cabin, glass, lights, plate,
// bumper, gloss and dirt. Heights are fractions of the box height, widths fractions of the box width.
struct CarStyle {
  double belt = 0.63;        // bottom of the glass
  double roof_inset = 0.15;  // cabin inset at the roof (each side)
  double belt_inset = 0.03;  // cabin inset at the belt line
  double corner = 0.08;      // roof corner radius
  double roof_band = 0.10;   // paint above the rear glass, fraction of the cabin height
  double pillar = 0.07;      // C-pillar width
  double clearance = 0.11;   // dark gap under the body
  double bumper_top = 0.30;
  int lights = 0;            // 0 corner blocks, 1 tall strips, 2 bar across, 3 corner blocks wrapping up
  double light_lo = 0.45, light_hi = 0.56, light_w = 0.20;
  Rgb light{235, 30, 40};
  double plate_z = 0.40;     // centre of the plate
  bool plate_yellow = false;
  int glass = 0;             // 0 dark, 1 dark with a bright sky reflection at the top, 2 bright
  double glass_level = 40.0;
  bool black_bumper = false;
  double gloss = 0.2;
  double dirt = 0.1;
  bool third_light = false;
};

CarStyle carStyle(const ObjectBox& box) {
  auto draw = [&box](int k) { return unit(hash3(box.texture_seed, 101 + k, 17)); };
  auto range = [&draw](int k, double lo, double hi) { return lo + (hi - lo) * draw(k); };
  CarStyle s;
  const double family = draw(0);
  if (family < 0.32) {  // saloon: low boot, small sloping rear window, narrow cabin
    s.belt = range(1, 0.60, 0.67);
    s.roof_inset = range(2, 0.16, 0.23);
    s.corner = range(3, 0.07, 0.12);
    s.lights = draw(4) < 0.6 ? 0 : 3;
  } else if (family < 0.64) {  // hatchback / estate
    s.belt = range(1, 0.56, 0.64);
    s.roof_inset = range(2, 0.10, 0.17);
    s.corner = range(3, 0.06, 0.10);
    s.lights = draw(4) < 0.4 ? 0 : (draw(4) < 0.75 ? 3 : 1);
  } else if (family < 0.85) {  // SUV
    s.belt = range(1, 0.58, 0.66);
    s.roof_inset = range(2, 0.07, 0.13);
    s.corner = range(3, 0.05, 0.09);
    s.lights = draw(4) < 0.35 ? 1 : (draw(4) < 0.7 ? 3 : 2);
  } else {  // van: upright cabin, tall glass, lights along the edges
    s.belt = range(1, 0.50, 0.58);
    s.roof_inset = range(2, 0.02, 0.06);
    s.corner = range(3, 0.03, 0.06);
    s.lights = draw(4) < 0.7 ? 1 : 0;
  }
  s.belt_inset = range(5, 0.01, 0.05);
  s.roof_band = range(6, 0.05, 0.18);
  s.pillar = range(7, 0.04, 0.11);
  s.clearance = range(8, 0.08, 0.14);
  s.bumper_top = s.clearance + range(9, 0.14, 0.22);
  s.light_w = s.lights == 1 ? range(10, 0.06, 0.11) : range(10, 0.14, 0.26);
  s.light_hi = s.belt - range(11, 0.02, 0.08);
  s.light_lo = s.lights == 1 ? s.bumper_top + range(12, 0.02, 0.08)
                             : s.light_hi - (s.lights == 2 ? range(12, 0.04, 0.07) : range(12, 0.08, 0.15));
  const double red = range(13, 0.0, 1.0);
  s.light = red < 0.25 ? Rgb{140, 18, 26} : (red < 0.8 ? Rgb{225, 28, 36} : Rgb{250, 70, 60});  // smoked to bright
  s.plate_z = draw(14) < 0.5 ? 0.5 * (s.clearance + s.bumper_top) + 0.03 : s.light_lo - range(15, 0.04, 0.08);
  s.plate_z = std::max(s.plate_z, s.clearance + 0.06);
  s.plate_yellow = draw(16) < 0.1;
  const double g = draw(17);
  s.glass = g < 0.6 ? 0 : (g < 0.85 ? 1 : 2);
  s.glass_level = s.glass == 2 ? range(18, 110, 185) : range(18, 18, 60);
  s.black_bumper = draw(19) < 0.35;
  s.gloss = range(20, 0.05, 0.45);
  s.dirt = draw(21) < 0.5 ? range(22, 0.0, 0.15) : range(22, 0.15, 0.45);
  s.third_light = draw(23) < 0.5;
  return s;
}

// Painted body: darker low down and towards the (curving) edges, a specular band under the shoulder,
// dirt splashed on the lower part.
Rgb bodyPaint(const ObjectBox& box, const CarStyle& s, double e, double y, double u, double z) {
  const double vertical = 0.70 + 0.34 * smoothstep(s.clearance, s.belt, y);
  const double curve = 1.0 - 0.38 * std::pow(e, 6.0);
  Rgb c = scaled(box.color, vertical * curve);
  const double band = (y - (s.belt - 0.05)) / 0.035;
  const double spec = s.gloss * std::exp(-band * band) * (1.0 - std::pow(e, 4.0));
  c = mix(c, Rgb{235, 235, 235}, spec);
  const double grime = s.dirt * (1.0 - smoothstep(s.clearance, s.belt, y)) *
                       (0.5 + 0.5 * valueNoise(u * 5.0, z * 7.0, box.texture_seed));
  return mix(c, Rgb{70, 62, 52}, grime);
}

// Outline of a car's rear or front face: the body up to the belt line with rounded shoulders, the cabin
// narrowing towards the roof with rounded corners, tyres below the body. False where the ray passes by.
bool insideCarOutline(const CarStyle& s, double e, double y, double aspect, double* rise_out) {
  // e: 0 at the centre, 1 at the edge; y: height fraction; aspect: width / height.
  if (y < s.clearance) return e > 0.62 && e < 0.9;  // tyres; the floor under the car shows between them
  if (y <= s.belt) {
    const double r = 0.05;  // shoulder radius (of the width)
    const double dy = (y - (s.belt - r * aspect)) / (r * aspect), dx = (e - (1.0 - 2 * r)) / (2 * r);
    return !(dy > 0.0 && dx > 0.0 && dx * dx + dy * dy > 1.0);
  }
  const double rise = (y - s.belt) / (1.0 - s.belt);
  *rise_out = rise;
  const double inset = s.belt_inset + (s.roof_inset - s.belt_inset) * std::pow(rise, 0.8);
  const double half = 1.0 - 2.0 * inset;  // the cabin's half width in e units
  if (e > half) return false;
  const double r = s.corner;  // roof corners
  const double ry = (y - (1.0 - r * aspect)) / (r * aspect), rx = (e - (half - 2 * r)) / (2 * r);
  return !(ry > 0.0 && rx > 0.0 && rx * rx + ry * ry > 1.0);
}

Rgb glassColor(const ObjectBox& box, const CarStyle& s, double e, double g) {
  // g: 0 at the bottom of the glass, 1 at its top.
  double level = s.glass_level * (0.85 + 0.3 * g);
  if (s.glass == 1) level += (150.0 - level) * smoothstep(0.55, 1.0, g);
  const double streak = 0.12 * valueNoise(e * 3.0 + g * 2.0, 0.5, box.texture_seed + 5);
  level *= 0.94 + streak;
  return {static_cast<float>(level * 0.92), static_cast<float>(level * 0.97), static_cast<float>(level * 1.06)};
}

Texel carRearOrFront(const ObjectBox& box, const CarStyle& s, bool rear, double u, double z) {
  const double w = box.width, H = box.height;
  const double x = std::max(0.0, std::min(1.0, u / w)), e = std::fabs(2.0 * x - 1.0), y = z / H;
  const double aspect = w / H;
  double rise = 0.0;
  if (!insideCarOutline(s, e, y, aspect, &rise)) return kTransparent;
  if (y < s.clearance) return solid(grey(static_cast<float>(18 + 10 * (y / s.clearance))));  // tyres
  if (y > s.belt) {  // cabin: glass inside pillars and roof band, else paint
    const double half = 1.0 - 2.0 * (s.belt_inset + (s.roof_inset - s.belt_inset) * std::pow(rise, 0.8));
    const double top = 1.0 - s.roof_band;
    const bool pane = rise > 0.05 && rise < top && e < half - 2.0 * s.pillar;
    if (!pane) {
      if (rear && s.third_light && rise > top && rise < top + 0.05 && e < 0.12) return solid(s.light);
      return solid(bodyPaint(box, s, e, std::min(y, s.belt), u, z));
    }
    Rgb glass = glassColor(box, s, e, (rise - 0.05) / (top - 0.05));
    if (!rear) glass = scaled(glass, 0.9);
    return solid(glass);
  }
  if (y < s.bumper_top) {  // bumper, with a dark gap along its top
    if (y > s.bumper_top - 0.012) return solid(grey(28));
    const double shade = 0.75 + 0.25 * smoothstep(s.clearance, s.bumper_top, y);
    const Rgb base = s.black_bumper ? grey(40) : bodyPaint(box, s, e, y, u, z);
    if (rear) {
      const double plate_h = 0.075 * 1.5 / H;
      if (std::fabs(y - s.plate_z) < 0.5 * plate_h && e < 0.29) {
        const Rgb paper = s.plate_yellow ? Rgb{225, 190, 40} : Rgb{225, 225, 215};
        const int glyph = static_cast<int>((x - 0.355) / 0.29 * 8.0);
        const bool ink = std::fabs(y - s.plate_z) < 0.3 * plate_h && e < 0.24 && glyph % 2 == 1;
        return solid(ink ? scaled(paper, 0.55) : paper);
      }
    }
    return solid(scaled(base, shade));
  }
  // Between the bumper and the glass: lights, the plate (when it is not on the bumper), boot lid.
  if (rear) {
    const bool band = y >= s.light_lo && y <= s.light_hi;
    bool lamp = false;
    if (s.lights == 0) lamp = band && e > 1.0 - 2.0 * s.light_w && e < 0.985;
    if (s.lights == 1) lamp = band && e > 1.0 - 2.0 * s.light_w && e < 0.99;
    if (s.lights == 2) lamp = band && e < 0.985;
    if (s.lights == 3) {
      lamp = (band && e > 1.0 - 2.0 * s.light_w && e < 0.985) ||
             (y >= s.light_lo && y <= s.belt - 0.015 && e > 1.0 - 0.8 * s.light_w && e < 0.985);
    }
    if (lamp) {
      const double inner = 1.0 - std::fabs(2.0 * (y - s.light_lo) / (s.light_hi - s.light_lo + 1e-9) - 1.0);
      if (s.lights != 2 && e > 1.0 - 2.0 * s.light_w && e < 1.0 - 1.4 * s.light_w && inner > 0.3 &&
          y < s.light_lo + 0.35 * (s.light_hi - s.light_lo)) {
        return solid(Rgb{215, 215, 210});  // reversing light
      }
      return solid(scaled(s.light, 0.8 + 0.25 * inner));
    }
    const double plate_h = 0.075 * 1.5 / H;
    if (std::fabs(y - s.plate_z) < 0.5 * plate_h + 0.01 && e < 0.31) {
      if (std::fabs(y - s.plate_z) >= 0.5 * plate_h || e >= 0.29) return solid(grey(30));  // recess
      const Rgb paper = s.plate_yellow ? Rgb{225, 190, 40} : Rgb{225, 225, 215};
      const int glyph = static_cast<int>((x - 0.355) / 0.29 * 8.0);
      const bool ink = std::fabs(y - s.plate_z) < 0.3 * plate_h && e < 0.24 && glyph % 2 == 1;
      return solid(ink ? scaled(paper, 0.55) : paper);
    }
    if (std::fabs(y - (s.light_hi + 0.5 * (s.belt - s.light_hi))) < 0.008 && e < 0.8) {
      return solid(scaled(bodyPaint(box, s, e, y, u, z), 0.6));  // boot lid edge
    }
  } else {
    if (y >= s.light_lo && y <= s.light_hi && e > 1.0 - 2.0 * s.light_w && e < 0.97) {
      return solid(Rgb{235, 235, 215});  // headlights
    }
    if (y >= s.bumper_top + 0.03 && y <= s.light_hi - 0.02 && e < 0.4) {  // grille
      const bool bar = static_cast<int>((y - s.bumper_top) / 0.025) % 2 == 0;
      return solid(grey(bar ? 70 : 28));
    }
  }
  return solid(bodyPaint(box, s, e, y, u, z));
}

// `f` is the distance from the car's front along its length.
Texel carSide(const ObjectBox& box, const CarStyle& s, double f, double z) {
  const double l = box.length, H = box.height, y = z / H, k = H / 1.5;
  const double wheel_r = 0.32 * k, wheel_z = 0.33 * k;
  const double belt = s.belt * H;
  for (double wheel_f : {0.18 * l, 0.80 * l}) {
    const double r = std::hypot(f - wheel_f, z - wheel_z);
    if (r < 0.15 * k) return solid(grey(150));  // hub cap
    if (r < wheel_r) return solid(grey(22));     // tyre
    if (r < wheel_r + 0.04 * k && z > wheel_z) return solid(grey(35));  // wheel arch
  }
  if (y < s.clearance) return kTransparent;
  const double e = std::fabs(2.0 * f / l - 1.0);
  if (z <= belt) {
    if (std::fabs(f - 0.42 * l) < 0.01 || std::fabs(f - 0.64 * l) < 0.01) {
      return solid(scaled(bodyPaint(box, s, 0.0, y, f, z), 0.5));
    }
    if (std::fabs(y - (s.belt - 0.1)) < 0.02 && (in(f, 0.46 * l, 0.50 * l) || in(f, 0.68 * l, 0.72 * l))) {
      return solid(grey(170));  // door handles
    }
    if (f < 0.03 * l && in(y, s.light_lo, s.light_hi)) return solid(Rgb{235, 235, 210});
    if (f > 0.97 * l && in(y, s.light_lo, s.light_hi)) return solid(s.light);
    return solid(bodyPaint(box, s, 0.6 * e, y, f, z));
  }
  const double rise = (z - belt) / (H - belt);
  const double back_top = s.roof_inset < 0.08 ? 0.97 : 0.88 - 0.3 * s.roof_inset;
  const double front = (0.28 + 0.14 * rise) * l, back = (0.97 - (0.97 - back_top) * rise) * l;
  if (f < front || f > back) return kTransparent;
  if (rise > 1.0 - s.roof_band || rise < 0.06 || f < front + 0.04 * l || f > back - 0.04 * l ||
      std::fabs(f - 0.57 * l) < 0.03 * l) {
    return solid(bodyPaint(box, s, 0.0, s.belt, f, z));
  }
  return solid(glassColor(box, s, 0.3, rise));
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

Texel objectTexel(const ObjectBox& box, const CarStyle& style, int face, double u, double z) {
  switch (box.object_class) {
    case ObjectClass::kCar:
      if (face == 0 || face == 1) return carRearOrFront(box, style, face == 1, u, z);
      return carSide(box, style, face == 2 ? u : box.length - u, z);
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

// The floor darkens under and next to an object (ambient occlusion; the dark shadow under a car).
constexpr double kShadowReach = 0.3;  // metres beyond the footprint
struct Footprint {
  double x, y, c, s, half_l, half_w, radius;
};
double contactShadow(const std::vector<Footprint>& feet, double px, double py) {
  double light = 1.0;
  for (const auto& f : feet) {
    const double rx = px - f.x, ry = py - f.y;
    if (rx * rx + ry * ry > f.radius * f.radius) continue;
    const double ox = std::max(0.0, std::fabs(f.c * rx + f.s * ry) - f.half_l);
    const double oy = std::max(0.0, std::fabs(-f.s * rx + f.c * ry) - f.half_w);
    const double d = std::hypot(ox, oy);
    if (d < kShadowReach) light = std::min(light, d > 0.0 ? 0.45 + 0.55 * smoothstep(0.0, kShadowReach, d) : 0.3);
  }
  return light;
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
  std::vector<CarStyle> styles;
  std::vector<Footprint> feet;
  for (auto& box : tinted) {
    box.color = objectTint(box);
    styles.push_back(carStyle(box));
    const double hl = 0.5 * box.length, hw = 0.5 * box.width;
    feet.push_back({box.x, box.y, std::cos(box.yaw), std::sin(box.yaw), hl, hw, std::hypot(hl, hw) + kShadowReach});
  }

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
        const Texel texel = objectTexel(*oh.box, styles[oh.box - tinted.data()], oh.hit.face,
                                        oh.hit.face_coordinate, z);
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
          const double fx = x + distance * dx, fy = y + distance * dy;
          color = scaled(floorTexel(fx, fy), contactShadow(feet, fx, fy));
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
