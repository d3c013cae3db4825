// site.cpp: the one reader of a site block, with its limits.
#include "drivers/json/site.hpp"

#include "drivers/json/field_reader.hpp"

namespace gyrorts::drivers {

site_config read_site(const field_reader& r) {
  site_config site;
  site.id = r.string("id", site.id);
  site.crs = r.string("crs", "");
  site.lat_deg = r.required_number("lat", -90.0, 90.0);
  site.lon_deg = r.required_number("lon", -180.0, 180.0);
  // From the deepest mine below a low geoid to the highest mountain, with room.
  site.mean_height = r.number("mean_height", 0.0, -12000.0, 9000.0);
  site.refraction_k = r.number("refraction_k", 0.13, -2.0, 2.0);
  // The Earth's radii of curvature lie between 6.33e6 m and 6.40e6 m.
  site.earth_radius = r.number("earth_radius", 6371000.0, 6.0e6, 6.5e6);
  // The geoid departs from the ellipsoid by -107 m to +86 m (EGM2008).
  site.geoid_separation = r.number("geoid_separation", 0.0, -150.0, 150.0);
  r.finish();
  return site;
}

}  // namespace gyrorts::drivers
