-- 0008_target_track.sql: the fused track of each target that several stations track (one row per
-- update of its filter), and the consistency alerts among the events.
-- geom: x = easting, y = northing, z = height in the configured CRS (the SRID of fixes.geom).
CREATE TABLE target_track (
  target text NOT NULL,
  t timestamptz NOT NULL,                          -- epoch of the station fix of this update
  updated_by text NOT NULL,                        -- the station whose fix it was
  seq bigint NOT NULL,                             -- per target within one run of the service
  northing double precision NOT NULL,
  easting double precision NOT NULL,
  height double precision NOT NULL,
  latitude double precision,                       -- deg, NULL where not known
  longitude double precision,
  ellipsoidal_height double precision,
  covariance double precision[] NOT NULL CHECK (cardinality(covariance) = 9), -- 3x3 (N, E, H), m^2
  velocity double precision[] NOT NULL CHECK (cardinality(velocity) = 3),     -- m/s (N, E, H)
  stations text[] NOT NULL,                        -- whose fixes the track holds
  geom geometry(PointZ) NOT NULL,
  stored_at timestamptz NOT NULL DEFAULT now(),
  PRIMARY KEY (target, t, updated_by)
);
CREATE INDEX target_track_geom ON target_track USING gist (geom);
COMMENT ON TABLE target_track IS 'fused track of a target seen by several stations';

ALTER TABLE events DROP CONSTRAINT events_kind_check;
ALTER TABLE events ADD CONSTRAINT events_kind_check
  CHECK (kind IN ('state_change', 'command', 'fault', 'alert'));
