# drivers/: can/ (issue 5), dds/ (issue 3), sensors/ (issue 4).
add_subdirectory(can)
add_subdirectory(dds)
add_subdirectory(sensors)
