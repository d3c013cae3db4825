-- 0005_face.sql: the advancing face with each set-up: the displacement from the station's previous
-- set-up split into advance (across the face line) and creep (along it), with sigmas, and the
-- corridors' anchors (where each target's corridor was given); service/station/face.hpp.
ALTER TABLE setups ADD COLUMN face jsonb NOT NULL DEFAULT '{}';
ALTER TABLE setups
  ADD COLUMN advance double precision
    GENERATED ALWAYS AS ((face #>> '{advance,advance}')::double precision) STORED,
  ADD COLUMN creep double precision
    GENERATED ALWAYS AS ((face #>> '{advance,creep}')::double precision) STORED;
COMMENT ON COLUMN setups.face IS 'advance since the previous set-up and corridor anchors (JSON)';
COMMENT ON COLUMN setups.advance IS 'm across the face line since the previous set-up (NULL: none)';
COMMENT ON COLUMN setups.creep IS 'm along the face line since the previous set-up (NULL: none)';
