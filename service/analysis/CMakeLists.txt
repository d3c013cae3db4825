# service/analysis: statistics of stored tracks (the paper's Tables 2-4).
target_sources(gyrorts_service PRIVATE track_analysis.cpp)
