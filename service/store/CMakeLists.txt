# service/store: PostgreSQL + PostGIS persistence (writer, journal, migrations, queries).
target_sources(gyrorts_service PRIVATE
  db_sink.cpp
  fix_writer.cpp
  journal.cpp
  journal_codec.cpp
  migrations.cpp
  pg_util.cpp
  queries.cpp
  seq_ceiling.cpp
  site.cpp
  site_versions.cpp
)
