// site.hpp: the site block (where on Earth the face is, and how distances are reduced there).
#pragma once

#include <string>

namespace gyrorts::drivers {

class field_reader;

// The same block in the service's configuration and in a simulator scene: docs/configuration.md
// ("site") lists the keys, their defaults and their limits.
struct site_config {
  std::string crs;  // "EPSG:4549", a PROJ string, or empty: the CGCS2000 3-degree zone of lat/lon
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double mean_height = 0.0;  // m above the ellipsoid, for the distance reduction
  double refraction_k = 0.13;
  double earth_radius = 6371000.0;
  double geoid_separation = 0.0;  // m, ellipsoidal height minus grid height (the user's geoid)
  std::string id = "site";        // names the site in the MQTT topics
};

// Reads and validates a site block; refuses unknown keys.
site_config read_site(const field_reader& r);

}  // namespace gyrorts::drivers
