# drivers/: can/ (issue 5), dds/ (issue 3), sensors/ (issue 4). Nothing is built here yet.
add_subdirectory(dds)
add_subdirectory(sensors)
