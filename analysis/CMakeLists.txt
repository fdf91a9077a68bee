# The analysis library (Sec. III measures and the GSL fits). It depends on the engine library
# for Frame/Observer/H5mdWriter; the engine never depends on it. CGAL lives in voronoi.cpp
# only, because one CGAL translation unit takes ~17 s to compile.
add_library(granseg_analysis STATIC
  stripe_width.cpp polygon.cpp voronoi.cpp domains.cpp temperature.cpp histogram.cpp fits.cpp
  measures.cpp run_file.cpp tables.cpp insitu.cpp offline.cpp reference_states.cpp export.cpp)
target_link_libraries(granseg_analysis
  PUBLIC granseg_sim GSL::gsl hdf5::hdf5
  PRIVATE CGAL::CGAL Boost::headers granseg_warnings)
