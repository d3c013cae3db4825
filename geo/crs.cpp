// crs.cpp: PROJ-backed projected CRS with one PJ_CONTEXT per thread and PJ objects cached per crs.
#include "geo/crs.hpp"

#include "geo/angles.hpp"

#include <proj.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace gyrorts::geo {

struct crs::impl {
  std::uint64_t id = 0;
  std::string definition;      // as given
  std::string factors_string;  // the projection as a plain PROJ operation (lam, phi in radians)
  std::string name;
  int epsg = 0;
  int geographic_epsg = 0;
  double central_meridian_deg = std::nan("");
};

namespace {

struct pj_deleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using pj_ptr = std::unique_ptr<PJ, pj_deleter>;

// The PROJ objects of one crs in one thread's context.
struct thread_objects {
  std::weak_ptr<const crs::impl> owner;
  pj_ptr transform;  // base geographic (lon, lat deg) -> (easting, northing), normalised axis order
  pj_ptr factors;    // the projection as an operation, for proj_factors
};

[[noreturn]] void fail(PJ_CONTEXT* ctx, std::string_view what, std::string_view definition) {
  const int err = proj_context_errno(ctx);
  std::string message = "CRS '" + std::string(definition) + "': " + std::string(what);
  if (err != 0) message += " (" + std::string(proj_context_errno_string(ctx, err)) + ")";
  proj_context_errno(ctx);
  throw std::invalid_argument(message);
}

// One context per thread, created on first use and destroyed (after its objects) at thread exit.
class thread_state {
 public:
  thread_state() : ctx_(proj_context_create()) {
    if (ctx_ == nullptr) throw std::runtime_error("proj_context_create failed");
    proj_log_level(ctx_, PJ_LOG_NONE);
  }
  ~thread_state() {
    objects_.clear();
    proj_context_destroy(ctx_);
  }
  thread_state(const thread_state&) = delete;
  thread_state& operator=(const thread_state&) = delete;

  PJ_CONTEXT* context() const { return ctx_; }

  const thread_objects& objects(const std::shared_ptr<const crs::impl>& state) {
    auto it = objects_.find(state->id);
    if (it != objects_.end()) return it->second;
    if (objects_.size() >= 64) purge_expired();
    thread_objects built;
    built.owner = state;
    built.transform = make_transform(state->definition);
    built.factors = pj_ptr(proj_create(ctx_, state->factors_string.c_str()));
    if (!built.factors) fail(ctx_, "cannot build the projection", state->factors_string);
    return objects_.emplace(state->id, std::move(built)).first->second;
  }

  // The projected CRS itself.
  pj_ptr make_crs(std::string_view definition) {
    std::string text(definition);
    if (text.find("+proj=") != std::string::npos && text.find("+type=crs") == std::string::npos) {
      text += " +type=crs";
    }
    pj_ptr p(proj_create(ctx_, text.c_str()));
    if (!p) fail(ctx_, "unknown to PROJ", definition);
    if (proj_get_type(p.get()) != PJ_TYPE_PROJECTED_CRS)
      fail(ctx_, "not a projected CRS", definition);
    return p;
  }

  pj_ptr make_transform(std::string_view definition) {
    const pj_ptr projected = make_crs(definition);
    const pj_ptr geographic(proj_crs_get_geodetic_crs(ctx_, projected.get()));
    if (!geographic) fail(ctx_, "has no geodetic base CRS", definition);
    const pj_ptr op(
        proj_create_crs_to_crs_from_pj(ctx_, geographic.get(), projected.get(), nullptr, nullptr));
    if (!op) fail(ctx_, "no operation from its geodetic CRS", definition);
    pj_ptr normalised(proj_normalize_for_visualization(ctx_, op.get()));
    if (!normalised) fail(ctx_, "cannot normalise the axis order", definition);
    return normalised;
  }

 private:
  void purge_expired() {
    for (auto it = objects_.begin(); it != objects_.end();) {
      it = it->second.owner.expired() ? objects_.erase(it) : std::next(it);
    }
  }

  PJ_CONTEXT* ctx_;
  std::unordered_map<std::uint64_t, thread_objects> objects_;
};

thread_state& this_thread() {
  thread_local thread_state state;
  return state;
}

std::atomic<std::uint64_t> next_id{1};

double central_meridian_of(PJ_CONTEXT* ctx, PJ* projected) {
  const pj_ptr conversion(proj_crs_get_coordoperation(ctx, projected));
  if (!conversion) return std::nan("");
  const int count = proj_coordoperation_get_param_count(ctx, conversion.get());
  for (int i = 0; i < count; ++i) {
    const char* name = nullptr;
    const char* code = nullptr;
    double value = 0.0;
    double unit_conv = 0.0;
    if (proj_coordoperation_get_param(ctx, conversion.get(), i, &name, nullptr, &code, &value,
                                      nullptr, &unit_conv, nullptr, nullptr, nullptr,
                                      nullptr) == 0) {
      continue;
    }
    // EPSG 8802: longitude of natural origin; 8822: longitude of false origin.
    const std::string_view c = code != nullptr ? code : "";
    if (c != "8802" && c != "8822") continue;
    // Return degrees exactly as written when the parameter is in degrees.
    return std::abs(unit_conv - deg_to_rad(1.0)) < 1e-15 ? value : rad_to_deg(value * unit_conv);
  }
  return std::nan("");
}

int epsg_of(PJ_CONTEXT* ctx, PJ* projected) {
  const char* auth = proj_get_id_auth_name(projected, 0);
  const char* code = proj_get_id_code(projected, 0);
  if (auth != nullptr && code != nullptr && std::string_view(auth) == "EPSG")
    return std::stoi(code);
  // A PROJ string or WKT without an id: accept an EPSG CRS only if PROJ finds it equivalent.
  int* confidence = nullptr;
  PJ_OBJ_LIST* list = proj_identify(ctx, projected, "EPSG", nullptr, &confidence);
  int found = 0;
  if (list != nullptr) {
    for (int i = 0; i < proj_list_get_count(list); ++i) {
      if (confidence[i] != 100) continue;
      const pj_ptr candidate(proj_list_get(ctx, list, i));
      const char* c = candidate ? proj_get_id_code(candidate.get(), 0) : nullptr;
      if (c != nullptr) {
        found = std::stoi(c);
        break;
      }
    }
    proj_list_destroy(list);
  }
  proj_int_list_destroy(confidence);
  return found;
}

void check_lat_lon(double lat_deg, double lon_deg) {
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg)) {
    throw std::invalid_argument("latitude and longitude must be finite numbers");
  }
  if (lat_deg < -90.0 || lat_deg > 90.0) {
    throw std::invalid_argument("latitude " + std::to_string(lat_deg) + " outside [-90, 90]");
  }
}

}  // namespace

crs::crs(std::shared_ptr<const impl> state) : impl_(std::move(state)) {}

crs crs::from_definition(std::string_view definition) {
  thread_state& ts = this_thread();
  PJ_CONTEXT* ctx = ts.context();
  const pj_ptr projected = ts.make_crs(definition);

  auto state = std::make_shared<impl>();
  state->id = next_id.fetch_add(1);
  state->definition = std::string(definition);
  const char* pname = proj_get_name(projected.get());
  state->name = pname != nullptr ? pname : "";
  state->epsg = epsg_of(ctx, projected.get());
  state->central_meridian_deg = central_meridian_of(ctx, projected.get());
  if (const pj_ptr base(proj_crs_get_geodetic_crs(ctx, projected.get())); base)
    state->geographic_epsg = epsg_of(ctx, base.get());

  // proj_factors wants the projection itself: PROJ 9.1 mishandles a CRS whose base geographic CRS
  // is latitude first (EPSG:4490), so export the conversion as a PROJ string (lam, phi radians).
  const char* as_string = proj_as_proj_string(ctx, projected.get(), PJ_PROJ_5, nullptr);
  if (as_string == nullptr) fail(ctx, "cannot be expressed as a PROJ string", definition);
  std::string factors(as_string);
  if (const auto pos = factors.find(" +type=crs"); pos != std::string::npos) factors.erase(pos, 10);
  state->factors_string = std::move(factors);

  std::shared_ptr<const impl> shared = std::move(state);
  ts.objects(shared);  // build (and validate) this thread's objects now
  return crs(std::move(shared));
}

double crs::zone_central_meridian_deg(double lon_deg) {
  return std::floor((lon_deg + 1.5) / 3.0) * 3.0;
}

crs crs::of_site(std::string_view definition, double lat_deg, double lon_deg) {
  return definition.empty() ? cgcs2000_zone(lat_deg, lon_deg) : from_definition(definition);
}

crs crs::cgcs2000_zone(double lat_deg, double lon_deg) {
  check_lat_lon(lat_deg, lon_deg);
  const double cm = zone_central_meridian_deg(lon_deg);
  // EPSG:4534 is CGCS2000 / 3-degree Gauss-Kruger CM 75E, ... EPSG:4554 CM 135E.
  if (cm >= 75.0 && cm <= 135.0) {
    const int code = 4534 + static_cast<int>((cm - 75.0) / 3.0);
    return from_definition("EPSG:" + std::to_string(code));
  }
  return from_definition("+proj=tmerc +lat_0=0 +lon_0=" + std::to_string(cm) +
                         " +k=1 +x_0=500000 +y_0=0 +ellps=GRS80 +units=m +no_defs");
}

double crs::central_meridian_deg() const {
  return impl_->central_meridian_deg;
}
std::string crs::name() const {
  return impl_->name;
}
std::string crs::definition() const {
  return impl_->definition;
}
int crs::epsg() const {
  return impl_->epsg;
}
int crs::geographic_epsg() const {
  return impl_->geographic_epsg;
}

grid_point crs::forward(double lat_deg, double lon_deg, double ellipsoidal_height) const {
  check_lat_lon(lat_deg, lon_deg);
  const thread_objects& objects = this_thread().objects(impl_);
  const PJ_COORD out =
      proj_trans(objects.transform.get(), PJ_FWD, proj_coord(lon_deg, lat_deg, 0, 0));
  if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y)) {
    throw std::invalid_argument("point outside the domain of CRS '" + impl_->definition + "'");
  }
  return {out.xy.y, out.xy.x, ellipsoidal_height};
}

geodetic crs::inverse(double northing, double easting) const {
  const thread_objects& objects = this_thread().objects(impl_);
  const PJ_COORD out =
      proj_trans(objects.transform.get(), PJ_INV, proj_coord(easting, northing, 0, 0));
  if (!std::isfinite(out.lp.lam) || !std::isfinite(out.lp.phi)) {
    throw std::invalid_argument("grid point outside the domain of CRS '" + impl_->definition + "'");
  }
  return {out.lp.phi, out.lp.lam};
}

projection_factors crs::factors(double lat_deg, double lon_deg) const {
  check_lat_lon(lat_deg, lon_deg);
  const thread_objects& objects = this_thread().objects(impl_);
  PJ* p = objects.factors.get();
  proj_errno_reset(p);
  const PJ_FACTORS f = proj_factors(p, proj_coord(deg_to_rad(lon_deg), deg_to_rad(lat_deg), 0, 0));
  if (proj_errno(p) != 0) {
    proj_errno_reset(p);
    throw std::invalid_argument("no projection factors at that point in CRS '" + impl_->definition +
                                "'");
  }
  // For a conformal projection h == k; PROJ differentiates numerically, so take their mean.
  return {0.5 * (f.meridional_scale + f.parallel_scale), f.meridian_convergence};
}

double convergence_approx(double lat_deg, double lon_deg, double central_meridian_deg) {
  return deg_to_rad(lon_deg - central_meridian_deg) * std::sin(deg_to_rad(lat_deg));
}

}  // namespace gyrorts::geo
