# The recorder component: the MCAP file format library (pure, no DDS) and, later, the recorder
# process that feeds it from DDS.
add_subdirectory(mcap)
