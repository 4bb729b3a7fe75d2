#The edge layer to the field 's log tools: MCAP files (zstd chunks, zlib' s CRC32) and the
#Foxglove messages they carry.It knows core only; app feeds it the mission.
interceptor_library(record SOURCES mcap_writer.cc foxglove.cc PUBLIC_DEPS
                        interceptor::core PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::ZSTD ZLIB::ZLIB)
