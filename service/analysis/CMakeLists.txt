# service/analysis: statistics of stored tracks (the paper's Tables 2-4), passes, SVG plots, report.
target_sources(gyrorts_service PRIVATE
  track_analysis.cpp
  passes.cpp
  advances.cpp
  plots.cpp
  report_plots.cpp
  report_tables.cpp
  svg_writer.cpp
  availability.cpp
  availability_report.cpp
)
