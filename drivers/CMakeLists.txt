# drivers/: formats/ (the floor shared with the off-board tools), can/ (issue 5), dds/ (issue 3),
# sensors/ (issue 4).
add_subdirectory(formats)
add_subdirectory(can)
add_subdirectory(dds)
add_subdirectory(sensors)
