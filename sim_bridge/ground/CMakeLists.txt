# The ground side: the ground station explorb-gs (station/), MCAP recording and playback
# (recording/), and explorb-report, which turns a run folder into metrics and a map (report/).
add_subdirectory(recording)
add_subdirectory(station)
add_subdirectory(report)
