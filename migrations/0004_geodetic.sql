-- 0004_geodetic.sql: each fix's latitude, longitude and ellipsoidal height, as the service computed
-- them (PROJ's inverse of the site's grid; ellipsoidal height = height + site.geoid_separation).
-- Rows stored before this migration have NULLs, which the writer fills from their grid coordinates
-- on its next connection. The views fixes_grid (geom in the site's SRID) and fixes_geographic
-- (longitude, latitude, ellipsoidal height in the grid's geographic CRS, EPSG:4490 for CGCS2000)
-- are made by the writer, which knows the SRIDs (docs/storage.md).
ALTER TABLE fixes
  ADD COLUMN latitude double precision,           -- deg, geographic CRS of the site's grid
  ADD COLUMN longitude double precision,          -- deg, east positive
  ADD COLUMN ellipsoidal_height double precision; -- m above the ellipsoid
CREATE INDEX fixes_geodetic_missing ON fixes (station, seq) WHERE latitude IS NULL;
COMMENT ON COLUMN fixes.latitude IS 'deg, geographic CRS of the site grid (CGCS2000: EPSG:4490)';
COMMENT ON COLUMN fixes.longitude IS 'deg, geographic CRS of the site grid (CGCS2000: EPSG:4490)';
COMMENT ON COLUMN fixes.ellipsoidal_height IS 'm: height + site.geoid_separation';
