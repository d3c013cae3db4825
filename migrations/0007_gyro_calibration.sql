-- 0007_gyro_calibration.sql: gyro calibrations determined by a station oriented from control
-- points (north seeks, docs/method.md): the site and station, the instrument's serial number, who
-- ran it, where, every run, the outlier test, and whether (when, by whom) it was accepted as the
-- instrument's constant. Only accepted calibrations are used by set-ups; an interrupted one is not
-- stored. Rows from before this migration (surface baselines) keep the defaults.
ALTER TABLE gyro_calibrations
  ADD COLUMN site text NOT NULL DEFAULT 'site',
  ADD COLUMN station text NOT NULL DEFAULT '',
  ADD COLUMN serial_number text NOT NULL DEFAULT '',
  ADD COLUMN instrument_name text NOT NULL DEFAULT '',
  ADD COLUMN operator text NOT NULL DEFAULT '',
  ADD COLUMN location jsonb NOT NULL DEFAULT '{}',    -- station, set-up, omega, convergence
  ADD COLUMN run_values jsonb NOT NULL DEFAULT '[]',  -- per run: hz, gyro azimuth, Delta, residual, w
  ADD COLUMN sigma_single double precision,           -- rad, of one run
  ADD COLUMN sigma_orientation double precision,      -- rad, of omega from the control points
  ADD COLUMN outlier_test jsonb NOT NULL DEFAULT '{}',
  ADD COLUMN accepted boolean NOT NULL DEFAULT false,
  ADD COLUMN accepted_at timestamptz,
  ADD COLUMN accepted_by text;
-- The constant in use: the latest accepted calibration of a site's instrument.
CREATE INDEX gyro_calibrations_accepted ON gyro_calibrations (site, serial_number, accepted_at)
  WHERE accepted;
