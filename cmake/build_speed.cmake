# Build-time levers that change how vodoe is compiled and linked, never what: included once from
# the top CMakeLists.txt, before the targets. CI builds everything from scratch twice (release and
# ASan + UBSan, scripts/test.sh), so these are measured against a cold ccache
# (bench/RESULTS.md, "CI time").
#
# mold (Debian's `mold`, scripts/install-deps.sh) links when it is installed: ~110 executables per
# build, each against the static libraries, and the ASan ones with debug information. An ASan test
# costs 1.7 CPU s with mold against 3.9 with ld.bfd (bench/RESULTS.md). -DVODOE_FAST_LINK=OFF keeps
# the system linker. Link options of the directory are not exported: the installed package does
# not ask its users for mold.
option(VODOE_FAST_LINK "Link with mold when it is installed" ON)
if(VODOE_FAST_LINK)
  find_program(VODOE_MOLD mold)
  if(VODOE_MOLD)
    include(CheckLinkerFlag)
    check_linker_flag(CXX -fuse-ld=mold VODOE_LINKER_MOLD)
    if(VODOE_LINKER_MOLD)
      add_link_options(-fuse-ld=mold)
    endif()
  endif()
endif()
