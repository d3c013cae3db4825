-- 0001_site.sql: PostGIS and the configured things of a site: instruments, stations, control
-- points, targets, gyro calibrations. Grid coordinates are northing, easting, height in metres.
CREATE EXTENSION IF NOT EXISTS postgis;

CREATE TABLE instruments (
  id text PRIMARY KEY,
  model text NOT NULL DEFAULT '',
  serial_number text NOT NULL DEFAULT '',
  transport text NOT NULL DEFAULT 'tcp',          -- tcp or serial
  address text NOT NULL DEFAULT '',               -- host:port or the serial device
  angle_sigma_arcsec double precision NOT NULL DEFAULT 0,
  distance_sigma_mm double precision NOT NULL DEFAULT 0,
  distance_sigma_ppm double precision NOT NULL DEFAULT 0,
  latency_ms double precision NOT NULL DEFAULT 0,
  updated_at timestamptz NOT NULL DEFAULT now()
);

CREATE TABLE stations (
  id text PRIMARY KEY,
  name text NOT NULL DEFAULT '',
  instrument text NOT NULL DEFAULT '',            -- instruments.id (not enforced: the config rules)
  approx_northing double precision NOT NULL DEFAULT 0,
  approx_easting double precision NOT NULL DEFAULT 0,
  approx_height double precision NOT NULL DEFAULT 0,
  instrument_height double precision NOT NULL DEFAULT 0,
  updated_at timestamptz NOT NULL DEFAULT now()
);

CREATE TABLE control_points (
  id text PRIMARY KEY,
  name text NOT NULL DEFAULT '',
  northing double precision NOT NULL,
  easting double precision NOT NULL,
  height double precision NOT NULL,
  sigma_northing double precision NOT NULL DEFAULT 0,
  sigma_easting double precision NOT NULL DEFAULT 0,
  sigma_height double precision NOT NULL DEFAULT 0,
  prism_constant double precision NOT NULL DEFAULT 0,   -- m
  reflector_height double precision NOT NULL DEFAULT 0, -- m above the mark
  updated_at timestamptz NOT NULL DEFAULT now()
);

CREATE TABLE targets (
  id text PRIMARY KEY,
  name text NOT NULL DEFAULT '',
  prism_constant double precision NOT NULL DEFAULT 0,
  reflector_height double precision NOT NULL DEFAULT 0,
  search_window jsonb NOT NULL DEFAULT '{}',      -- the configured search window
  region jsonb NOT NULL DEFAULT '{}',             -- the expected corridor and distance band
  updated_at timestamptz NOT NULL DEFAULT now()
);

CREATE TABLE gyro_calibrations (
  id bigserial PRIMARY KEY,
  instrument text NOT NULL,                       -- instruments.id
  calibrated_at timestamptz NOT NULL,
  gyro_constant double precision NOT NULL,        -- rad: gyro north + constant = true north
  sigma double precision NOT NULL,                -- rad, of the mean
  runs integer NOT NULL DEFAULT 1,
  baseline jsonb NOT NULL DEFAULT '{}',           -- the known baseline (points, azimuth)
  notes text NOT NULL DEFAULT '',
  stored_at timestamptz NOT NULL DEFAULT now()
);
CREATE INDEX gyro_calibrations_instrument_time ON gyro_calibrations (instrument, calibrated_at);
