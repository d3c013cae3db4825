# service/records: the survey records' pure logic (list versions, what wins at start, site rows).
target_sources(gyrorts_service PRIVATE
  list_diff.cpp
  site_rows_of.cpp
  start_rule.cpp
)
