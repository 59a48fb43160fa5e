# The CTest firmware (label firmware): the C99 output of generated/mepam (and,
# for the images of 1., generated/gough_stewart) on a Cortex-M4F and on armhf.
#   cmake -DSRC=<project root> -DOUT=<scratch dir> -DHOST_CC=<C compiler>
#         -DSTATES=<firmware_trajectory_states binary> -DPYTHON3=<python3> -P check.cmake
# 1. Cortex-M4F (-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os
#    -Werror): per mechanism, m4_image.c calls <mech>_fixed_pipeline_ki_base_f
#    and, in a second image, <mech>_fixed_ddm_ki_base_f; the image is linked with --gc-sections against
#    newlib's libm and newlib-nano's libc only (-nostdlib ... -lm -lc_nano, no
#    libgcc, no start files); of libc it may take only errno (newlib's libm
#    wrappers set it: lib_a-errno.o, lib_a-impure.o); the image must hold no
#    malloc and no __aeabi_d* (soft double in a float path). stack_depth.py
#    reads the image's disassembly and prints its worst stack depth from
#    reset_handler, newlib's libm included, with the path; it fails if a
#    reachable function cannot be analysed (recursion, indirect call, unknown
#    sp write) or if its frame for a function differs from -fstack-usage's.
#    The depth is reported, not asserted.
# 2. Every fixed-mode function on the M4F: .text bytes and stack frame
#    (-fstack-usage) per precision, printed as a table (docs/firmware.md).
# 3. armhf: trajectory_driver.c runs both functions, double and float, along
#    trajectory A under qemu-arm; the host build of the same driver is the
#    reference (double within 1e-14, float within 1e-5, statuses equal).
cmake_minimum_required(VERSION 3.18)

foreach(var SRC OUT HOST_CC STATES PYTHON3)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "firmware check.cmake: -D${var}=... is required")
  endif()
endforeach()
foreach(tool arm-none-eabi-gcc arm-none-eabi-nm arm-none-eabi-size arm-none-eabi-objdump arm-linux-gnueabihf-gcc
             qemu-arm)
  string(REPLACE "-" "_" var ${tool})
  find_program(${var} ${tool})
  if(NOT ${var})
    message(FATAL_ERROR "firmware: ${tool} not found; tools/setup installs it (gcc-arm-none-eabi, "
                        "libnewlib-arm-none-eabi, gcc-arm-linux-gnueabihf, libc6-dev-armhf-cross, qemu-user)")
  endif()
endforeach()

set(c ${SRC}/generated/mepam/c)
set(here ${SRC}/tests/firmware)
set(warnings -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror)
set(m4 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
set(m4_compile ${arm_none_eabi_gcc} ${m4} -Os -std=c99 ${warnings} -fno-math-errno -ffunction-sections
               -fdata-sections -fstack-usage)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/m4 ${OUT}/m4_all ${OUT}/armhf ${OUT}/host)

function(run)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "firmware: failed (${rc}): ${cmd}\n${out}${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# --- 1. the M4F images -------------------------------------------------------------
# Per mechanism, name:joints:height: the generated folder, its joint count (3 a
# leg) and a platform height inside its workspace (B_R_P = I), for m4_image.c.
foreach(entry mepam:9:0.26f gough_stewart:18:0.45f)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 mech)
  list(GET entry 1 joints)
  list(GET entry 2 height)
  set(mc ${SRC}/generated/${mech}/c)
  foreach(name ${mech}_fixed_pipeline_ki_base ${mech}_fixed_ddm_ki_base)
    run(${m4_compile} -c ${mc}/${name}.c -o ${OUT}/m4/${name}.o)
  endforeach()
  foreach(kind pipeline both)
    set(image ${mech}_${kind})
    set(flags -DPKMDYN_FIRMWARE_HEADER="${mech}_fixed.h" -DPKMDYN_FIRMWARE_MECHANISM=${mech}
              -DPKMDYN_FIRMWARE_JOINTS=${joints} -DPKMDYN_FIRMWARE_HEIGHT=${height})
    set(image_objects ${OUT}/m4/${image}.o ${OUT}/m4/${mech}_fixed_pipeline_ki_base.o)
    if(kind STREQUAL "both")
      list(APPEND flags -DPKMDYN_FIRMWARE_DIRECT_MODEL)
      list(APPEND image_objects ${OUT}/m4/${mech}_fixed_ddm_ki_base.o)
    endif()
    run(${m4_compile} ${flags} -I${mc} -c ${here}/m4_image.c -o ${OUT}/m4/${image}.o)
    run(${arm_none_eabi_gcc} ${m4} -nostdlib -nostartfiles -T ${here}/m4.ld -Wl,--gc-sections
        -Wl,-Map=${OUT}/m4/${image}.map -o ${OUT}/m4/${image}.elf ${image_objects} -lm -lc_nano)
    file(STRINGS ${OUT}/m4/${image}.map members REGEX "^[^ ].*lib[a-z_]+\\.a\\([^)]+\\)$")
    foreach(member ${members})
      string(REGEX MATCH "(lib[a-z_]+\\.a)\\(([^)]+)\\)$" m "${member}")
      if(NOT CMAKE_MATCH_1 STREQUAL "libm.a" AND NOT CMAKE_MATCH_2 MATCHES "^lib_a-(errno|impure)\\.o$")
        message(FATAL_ERROR "firmware: the M4F image needs ${CMAKE_MATCH_1}(${CMAKE_MATCH_2}), outside libm and errno")
      endif()
    endforeach()
    run(${arm_none_eabi_nm} ${OUT}/m4/${image}.elf)
    set(symbols "${run_output}")
    foreach(forbidden "malloc" "__aeabi_d[a-z0-9_]*")
      string(REGEX MATCH "[ \t](${forbidden})\n" hit "${symbols}")
      if(hit)
        message(FATAL_ERROR "firmware: the M4F image holds ${CMAKE_MATCH_1} (see ${OUT}/m4/${image}.map)")
      endif()
    endforeach()
    # Worst stack from reset_handler over the call graph, cross-checked with -fstack-usage.
    set(stack_usage --su ${OUT}/m4/${image}.su --su ${OUT}/m4/${mech}_fixed_pipeline_ki_base.su)
    if(kind STREQUAL "both")
      list(APPEND stack_usage --su ${OUT}/m4/${mech}_fixed_ddm_ki_base.su)
    endif()
    run(${PYTHON3} ${here}/stack_depth.py --objdump ${arm_none_eabi_objdump} --elf ${OUT}/m4/${image}.elf
        --root reset_handler --label "M4F image, ${image}" ${stack_usage})
    string(STRIP "${run_output}" stack)
    message(STATUS "${stack}")
    run(${arm_none_eabi_size} -A ${OUT}/m4/${image}.elf)
    string(REGEX MATCH "\\.text[ \t]+([0-9]+)" m "${run_output}")
    set(text ${CMAKE_MATCH_1})
    string(REGEX MATCH "\\.data[ \t]+([0-9]+)" m "${run_output}")
    set(data ${CMAKE_MATCH_1})
    string(REGEX MATCH "\\.bss[ \t]+([0-9]+)" m "${run_output}")
    message(STATUS "M4F image, ${image} (-Os, newlib libm): .text ${text} B, .data ${data} B, .bss ${CMAKE_MATCH_1} B")
    run(${arm_none_eabi_nm} -S --size-sort ${OUT}/m4/${image}.elf)
    string(REGEX MATCHALL "[0-9a-f]+ [0-9a-f]+ [Tt] [a-z_0-9]+" funcs "${run_output}")
    set(library "")
    foreach(f ${funcs})
      string(REGEX REPLACE "^[0-9a-f]+ ([0-9a-f]+) [Tt] ([a-z_0-9]+)$" "\\2;\\1" f "${f}")
      list(GET f 0 fname)
      list(GET f 1 fsize)
      math(EXPR fsize "0x${fsize}")
      string(APPEND library " ${fname} ${fsize}")
    endforeach()
    message(STATUS "  its functions (bytes):${library}")
  endforeach()
endforeach()

# --- 2. every fixed-mode function on the M4F ----------------------------------------
file(GLOB fixed_sources ${c}/mepam_fixed_*.c)
set(table "| function | .text float (B) | stack float (B) | .text double (B) | stack double (B) |\n|---|---:|---:|---:|---:|\n")
set(total_f 0)
set(total_d 0)
foreach(source ${fixed_sources})
  get_filename_component(name ${source} NAME_WE)
  run(${m4_compile} -c ${source} -o ${OUT}/m4_all/${name}.o)
  run(${arm_none_eabi_nm} -S ${OUT}/m4_all/${name}.o)
  set(sizes "${run_output}")
  file(READ ${OUT}/m4_all/${name}.su stack)
  set(cells "")
  foreach(suffix f d)
    string(REGEX MATCH "[0-9a-f]+ ([0-9a-f]+) T ${name}_${suffix}\n" m "${sizes}")
    math(EXPR bytes "0x${CMAKE_MATCH_1}")
    string(REGEX MATCH "${name}_${suffix}[ \t]+([0-9]+)" m "${stack}")
    string(APPEND cells " ${bytes} | ${CMAKE_MATCH_1} |")
    math(EXPR total_${suffix} "${total_${suffix}} + ${bytes}")
  endforeach()
  string(REPLACE "mepam_fixed_" "" short ${name})
  string(APPEND table "| ${short} |${cells}\n")
endforeach()
list(LENGTH fixed_sources n_fixed)
string(APPEND table "| all ${n_fixed} | ${total_f} | | ${total_d} | |\n")
message(STATUS "fixed mode on the M4F, -Os, per function:\n${table}")

# --- 3. armhf under qemu-arm against the host --------------------------------------
run(${STATES} ${OUT}/states_A.txt)
set(driver_sources ${here}/trajectory_driver.c ${c}/mepam_fixed_pipeline_ki_base.c ${c}/mepam_fixed_ddm_ki_base.c)
run(${arm_linux_gnueabihf_gcc} -std=c99 -O2 ${warnings} -static -I${c} ${driver_sources} -o ${OUT}/armhf/driver -lm)
run(${HOST_CC} -std=c99 -O2 ${warnings} -I${c} ${driver_sources} -o ${OUT}/host/driver -lm)
run(${qemu_arm} ${OUT}/armhf/driver run ${OUT}/states_A.txt ${OUT}/armhf/out.txt)
run(${OUT}/host/driver run ${OUT}/states_A.txt ${OUT}/host/out.txt)
run(${OUT}/host/driver compare ${OUT}/armhf/out.txt ${OUT}/host/out.txt)
string(REGEX MATCHALL "column [0-9]+: [^\n]+" errors "${run_output}")
message(STATUS "armhf (qemu-arm) against x86 along trajectory A, relative error per column: ${errors}")
