# tests/check_docs.cmake - the repository stands alone (ctest: docs_self_contained).
#   cmake -DSRC=<source dir> -P tests/check_docs.cmake
# Fails, naming file and line, when a tracked file
#   - names the folder beside the repository that a user's clone does not have (the
#     pattern is put together below from two pieces, so this file does not name it), or
#   - cites a section of the specification ("spec §N", "spec's §N", "spec section N",
#     "specification §N", "specification.md §N", "§N of the specification", with lists
#     and ranges such as "spec §2, §3" and "spec §1–§3") whose number N or N.M is not a
#     heading number of docs/specification.md ("## N. Title", "### N.M Title"), or
#   - cites an issue-tracker number ("issue 12"), which a clone cannot open.
# Files: `git ls-files` in SRC; without git or a .git there, every file under the source
# folders. Binary files (by extension) and this file are not read.
cmake_minimum_required(VERSION 3.16)

if(NOT DEFINED SRC)
  message(FATAL_ERROR "check_docs: pass the source directory as -DSRC=<dir>")
endif()
get_filename_component(SRC "${SRC}" ABSOLUTE)
set(self "tests/check_docs.cmake")
set(spec_rel "docs/specification.md")

# ---- the sections the specification has --------------------------------------------
if(NOT EXISTS "${SRC}/${spec_rel}")
  message(FATAL_ERROR "check_docs: ${spec_rel} is missing")
endif()
file(STRINGS "${SRC}/${spec_rel}" spec_headings REGEX "^#+ +[0-9]+(\\.[0-9]+)*\\.? ")
set(sections "")
foreach(h IN LISTS spec_headings)
  string(REGEX MATCH "^#+ +([0-9]+(\\.[0-9]+)*)" _ "${h}")
  list(APPEND sections "${CMAKE_MATCH_1}")
endforeach()
if(NOT sections)
  message(FATAL_ERROR "check_docs: ${spec_rel} has no numbered headings")
endif()

# ---- the files -----------------------------------------------------------------------
set(files "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -c core.quotepath=off ls-files
                  WORKING_DIRECTORY "${SRC}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_docs: git ls-files in ${SRC} failed: ${err}")
  endif()
  string(REGEX REPLACE "\n$" "" out "${out}")
  string(REPLACE "\n" ";" files "${out}")
  set(listed_by "git ls-files")
else()
  file(GLOB top RELATIVE "${SRC}" "${SRC}/*.txt" "${SRC}/*.md" "${SRC}/*.json" "${SRC}/.gitignore")
  file(GLOB_RECURSE deep RELATIVE "${SRC}"
       "${SRC}/.ci/*" "${SRC}/cmake/*" "${SRC}/configs/*" "${SRC}/docs/*" "${SRC}/flight/*"
       "${SRC}/ground/*" "${SRC}/sim/*" "${SRC}/tests/*" "${SRC}/tools/*" "${SRC}/python/*" "${SRC}/examples/*")
  set(files ${top} ${deep})
  set(listed_by "globbing the source folders")
endif()

# ---- the patterns --------------------------------------------------------------------
set(dots "..")
set(outside "${dots}/shared")
set(num "[0-9]+(\\.[0-9]+)?")
# A citation: its words, then the first number and any further "§M" joined by a comma,
# "and", "or", "to" or a dash (both ASCII and en dash).
set(more "( ?(,|and|or|to|-|–) ?§ ?${num})*")
# (Two expressions: CMake's regex engine allows only nine groups in one.)
set(cite_a "spec[a-z.']* ?(§|sections?) ?${num}${more}")
set(cite_b "§ ?${num}${more} of (the|this) spec")
set(binary_ext png jpg jpeg gif bin tif tiff gz zip npy pdf)

set(failures "")
set(nfail 0)
set(nread 0)
foreach(rel IN LISTS files)
  if(rel STREQUAL self OR IS_DIRECTORY "${SRC}/${rel}" OR NOT EXISTS "${SRC}/${rel}")
    continue()
  endif()
  get_filename_component(ext "${rel}" LAST_EXT)
  string(TOLOWER "${ext}" ext)
  string(REGEX REPLACE "^\\." "" ext "${ext}")
  if(ext IN_LIST binary_ext)
    continue()
  endif()
  file(READ "${SRC}/${rel}" text)
  math(EXPR nread "${nread} + 1")
  string(TOLOWER "${text}" lower)
  string(FIND "${lower}" "${outside}" has_outside)
  string(FIND "${lower}" "spec" has_spec)
  if(has_outside EQUAL -1 AND has_spec EQUAL -1)
    continue()
  endif()
  # One list element per line: protect the characters CMake lists treat specially.
  string(REPLACE ";" "<semicolon>" lower "${lower}")
  string(REPLACE "[" "<lbracket>" lower "${lower}")
  string(REPLACE "]" "<rbracket>" lower "${lower}")
  string(REPLACE "\\" "<backslash>" lower "${lower}")
  string(REPLACE "\n" ";" lines "${lower}")
  set(lineno 0)
  foreach(line IN LISTS lines)
    math(EXPR lineno "${lineno} + 1")
    string(FIND "${line}" "${outside}" at)
    if(NOT at EQUAL -1)
      string(APPEND failures "\n  ${rel}:${lineno}: names ${outside}, which a clone of the repository does not have")
      math(EXPR nfail "${nfail} + 1")
    endif()
    # An issue-tracker number means nothing to someone with only the repository.
    if(line MATCHES "(^|[^a-z])issues? ?#?[0-9]")
      string(APPEND failures "\n  ${rel}:${lineno}: cites an issue number; name the section, test or table instead")
      math(EXPR nfail "${nfail} + 1")
    endif()
    string(FIND "${line}" "spec" at)
    if(at EQUAL -1)
      continue()
    endif()
    string(REGEX MATCHALL "${cite_a}" cites_a "${line}")
    string(REGEX MATCHALL "${cite_b}" cites_b "${line}")
    set(cites ${cites_a} ${cites_b})
    foreach(c IN LISTS cites)
      string(REGEX REPLACE " of (the|this) spec$" "" c_nums "${c}")
      string(REGEX REPLACE "^spec[a-z.']* ?(§|sections?) ?" "" c_nums "${c_nums}")
      string(REGEX MATCHALL "${num}" ns "${c_nums}")
      foreach(n IN LISTS ns)
        if(NOT n IN_LIST sections)
          string(APPEND failures "\n  ${rel}:${lineno}: cites \"${c}\", but ${spec_rel} has no section ${n}")
          math(EXPR nfail "${nfail} + 1")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(nread EQUAL 0)
  message(FATAL_ERROR "check_docs: no files to read in ${SRC} (${listed_by})")
endif()
list(JOIN sections ", " section_list)
if(nfail GREATER 0)
  message(FATAL_ERROR "check_docs: ${nfail} problem(s) in the ${nread} files of ${SRC} (${listed_by}); "
                      "sections of ${spec_rel}: ${section_list}${failures}")
endif()
list(LENGTH sections nsec)
message(STATUS "check_docs: ${nread} files (${listed_by}) name nothing outside the repository and cite only the ${nsec} sections of ${spec_rel}")
