obscura_test(accel_tests accel/ray_stream_test.cpp)
