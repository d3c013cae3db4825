-- 0006_site_records.sql: the site itself, the site tables keyed by site (one database may hold
-- several), every version of the control point and target lists (who, when, what changed), and
-- what each set-up used (the control point list's version, the gyro calibration).
CREATE TABLE sites (
  id text PRIMARY KEY,
  crs text NOT NULL DEFAULT '',                   -- as configured; empty: the CGCS2000 3-degree zone
  lat_deg double precision NOT NULL DEFAULT 0,
  lon_deg double precision NOT NULL DEFAULT 0,
  mean_height double precision NOT NULL DEFAULT 0,
  geoid_separation double precision NOT NULL DEFAULT 0,
  updated_at timestamptz NOT NULL DEFAULT now()
);

ALTER TABLE instruments ADD COLUMN site text NOT NULL DEFAULT 'site';
ALTER TABLE instruments DROP CONSTRAINT instruments_pkey, ADD PRIMARY KEY (site, id);
ALTER TABLE stations ADD COLUMN site text NOT NULL DEFAULT 'site';
ALTER TABLE stations DROP CONSTRAINT stations_pkey, ADD PRIMARY KEY (site, id);
ALTER TABLE control_points ADD COLUMN site text NOT NULL DEFAULT 'site';
ALTER TABLE control_points DROP CONSTRAINT control_points_pkey, ADD PRIMARY KEY (site, id);
ALTER TABLE targets ADD COLUMN site text NOT NULL DEFAULT 'site';
ALTER TABLE targets DROP CONSTRAINT targets_pkey, ADD PRIMARY KEY (site, id);

CREATE TABLE site_list_versions (
  site text NOT NULL,
  kind text NOT NULL CHECK (kind IN ('control_points', 'targets')),
  version integer NOT NULL CHECK (version >= 1),  -- 1, 2, ... per site and kind
  changed_at timestamptz NOT NULL DEFAULT now(),
  changed_by text NOT NULL,                       -- the token's name, or 'config'
  source text NOT NULL CHECK (source IN ('config', 'api')),
  changes jsonb NOT NULL,                         -- {"added", "removed", "changed", "reordered"}
  list jsonb NOT NULL,                            -- the whole list, as GET serves it
  PRIMARY KEY (site, kind, version)
);

-- NULL: not known (stored before this migration). gyro_calibration NULL with a known version: the
-- configured gyro_constant_arcsec was used.
ALTER TABLE setups
  ADD COLUMN control_points_version integer,
  ADD COLUMN gyro_calibration bigint;
