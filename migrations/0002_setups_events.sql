-- 0002_setups_events.sql: station set-ups (backsight or free station) and station events (state
-- changes, commands with the role that gave them, faults).
CREATE TABLE setups (
  station text NOT NULL,
  id bigint NOT NULL,                             -- assigned by the station, increasing
  t timestamptz NOT NULL,
  northing double precision NOT NULL,
  easting double precision NOT NULL,
  height double precision NOT NULL,
  omega double precision NOT NULL,                -- rad: grid azimuth of the circle's zero
  convergence double precision NOT NULL,          -- rad
  gyro_constant double precision NOT NULL,        -- rad
  covariance double precision[] NOT NULL CHECK (cardinality(covariance) = 16), -- 4x4 (N, E, H, omega)
  method text NOT NULL,                           -- backsight or free_station
  residuals jsonb NOT NULL DEFAULT '[]',          -- per control point
  sigma0 double precision NOT NULL,
  quality text NOT NULL DEFAULT 'ok',
  stored_at timestamptz NOT NULL DEFAULT now(),
  PRIMARY KEY (station, id)
);
CREATE INDEX setups_station_time ON setups (station, t);

CREATE TABLE events (
  id bigserial PRIMARY KEY,
  station text NOT NULL,
  t timestamptz NOT NULL,
  kind text NOT NULL CHECK (kind IN ('state_change', 'command', 'fault')),
  from_state text NOT NULL DEFAULT '',
  state text NOT NULL DEFAULT '',
  reason text NOT NULL DEFAULT '',
  role text NOT NULL DEFAULT '',                  -- command: the role that gave it
  stored_at timestamptz NOT NULL DEFAULT now()
);
CREATE INDEX events_station_time ON events (station, t);
-- An event replayed from the journal after an ambiguous commit is the same row: ignore it.
CREATE UNIQUE INDEX events_dedup ON events
  (station, t, kind, md5(from_state || chr(31) || state || chr(31) || reason || chr(31) || role));
