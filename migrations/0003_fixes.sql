-- 0003_fixes.sql: the fixes (the tracks the geological model reads), unique per (station, seq).
-- geom: x = easting, y = northing, z = height in the configured CRS. The column is created without
-- an SRID; the writer sets it to the configured one (ALTER ... TYPE geometry(PointZ, srid)) on its
-- first connection, and refuses to change it once fixes are stored in another SRID.
CREATE TABLE fixes (
  station text NOT NULL,
  seq bigint NOT NULL,                            -- per station, never repeated
  target text NOT NULL,
  setup_id bigint NOT NULL,                       -- setups.id of the same station
  measured_at timestamptz NOT NULL,               -- measurement epoch
  received_at timestamptz NOT NULL,
  hz double precision NOT NULL,                   -- rad, clockwise circle reading
  v double precision NOT NULL,                    -- rad, zenith angle
  slope double precision NOT NULL,                -- m
  northing double precision NOT NULL,
  easting double precision NOT NULL,
  height double precision NOT NULL,
  covariance double precision[] NOT NULL CHECK (cardinality(covariance) = 9), -- 3x3 (N, E, H), m^2
  velocity double precision[] NOT NULL CHECK (cardinality(velocity) = 3),     -- m/s (N, E, H)
  smoothed_northing double precision NOT NULL,    -- Kalman position
  smoothed_easting double precision NOT NULL,
  smoothed_height double precision NOT NULL,
  quality bigint NOT NULL CHECK (quality BETWEEN 0 AND 4294967295), -- service::quality_flag bits
  geom geometry(PointZ) NOT NULL,
  stored_at timestamptz NOT NULL DEFAULT now(),
  PRIMARY KEY (station, seq)
);
CREATE INDEX fixes_target_time ON fixes (target, measured_at);
CREATE INDEX fixes_geom ON fixes USING gist (geom);
COMMENT ON COLUMN fixes.geom IS 'x = easting, y = northing, z = height in the configured CRS';
