obscura_test(accel_tests accel/ray_stream_test.cpp accel/instancing_test.cpp)
