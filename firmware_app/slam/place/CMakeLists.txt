# Place recognition by appearance (issue 7): the bag-of-binary-words vocabulary, the keyframe
# database (inverted index) and explorb-vocab-train, which made the shipped orb-vocabulary.bin.
add_library(explorb_slam_place STATIC Vocabulary.cpp VocabularyTraining.cpp Hamming.cpp KeyFrameDatabase.cpp)
target_include_directories(explorb_slam_place PUBLIC ${PROJECT_SOURCE_DIR})
# The onboard binary loads the shipped vocabulary from the source tree unless configured otherwise.
target_compile_definitions(explorb_slam_place PUBLIC
  EXPLORB_VOCABULARY_FILE="${PROJECT_SOURCE_DIR}/firmware_app/slam/place/orb-vocabulary.bin")
target_link_libraries(explorb_slam_place PUBLIC opencv_core explorb_slam_features PRIVATE explorb_formats explorb_warnings)

add_executable(explorb-vocab-train VocabTrain.cpp)
target_link_libraries(explorb-vocab-train PRIVATE explorb_config explorb_slam_place explorb_slam_tracking explorb_formats opencv_imgcodecs
                      explorb_warnings)
