rgbdlab_add_test(filters_test DEPS rgbdlab::slam_filters rgbdlab::geometry rgbdlab::pcl TBB::tbb)
