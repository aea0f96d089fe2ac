# Finds FFmpeg's libraries (Debian's libavcodec-dev, libavformat-dev,
# libavutil-dev, libswscale-dev), which write the videos of episodes, and
# defines the imported target FFmpeg::FFmpeg. Debian ships them with
# pkg-config files only; pkg-config's own imported target carries them all.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_FFmpeg QUIET IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(FFmpeg REQUIRED_VARS PC_FFmpeg_LINK_LIBRARIES
                                  VERSION_VAR PC_FFmpeg_libavcodec_VERSION)
if(FFmpeg_FOUND AND NOT TARGET FFmpeg::FFmpeg)
  add_library(FFmpeg::FFmpeg INTERFACE IMPORTED)
  target_link_libraries(FFmpeg::FFmpeg INTERFACE PkgConfig::PC_FFmpeg)
endif()
