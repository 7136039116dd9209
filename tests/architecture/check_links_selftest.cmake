# cmake -DWORK=<scratch folder> -DCHECKER=<check_links.cmake> -P check_links_selftest.cmake: the link check can
# fail. A small repository with one broken link of each kind (a link, an image, a reference definition, a named
# .md path, a link that leaves the repository) must fail naming each of them and none of the good ones; the
# same repository with the broken lines taken out must pass.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/repo/docs/images" "${WORK}/repo/build/docs")
file(WRITE "${WORK}/outside.md" "# outside the repository\n")
file(WRITE "${WORK}/repo/docs/guide.md" "# Guide\n\n## A section\n")
file(WRITE "${WORK}/repo/docs/images/a.png" "not really a png")
file(WRITE "${WORK}/repo/build/docs/ignored.md" "[in a build folder](nowhere.md)\n")
set(good
    "[guide](docs/guide.md), [section](docs/guide.md#a-section), [web](https://example.org/x.md), [top](#top)"
    "![picture](docs/images/a.png) and `docs/guide.md` and (docs/guide.md#a-section)"
    "[ref]: docs/guide.md"
    "```"
    "[in a fence](docs/fenced-away.md) docs/fenced-away.md"
    "```")
set(broken
    "[broken link](docs/missing.md)"
    "![broken image](docs/images/missing.png)"
    "[broken-ref]: docs/missing-ref.md"
    "see `docs/bench-gone.md` for the figures"
    "[outside](../outside.md)")
string(REPLACE ";" "\n" good_text "${good}")
string(REPLACE ";" "\n" broken_text "${broken}")
file(WRITE "${WORK}/repo/README.md" "# Fixture\n\n${good_text}\n${broken_text}\n")

execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${WORK}/repo -P "${CHECKER}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "the link check passed a repository with broken links:\n${out}")
endif()
foreach(expected "README.md:9: link 'docs/missing.md'" "README.md:10: link 'docs/images/missing.png'"
                 "README.md:11: link 'docs/missing-ref.md'" "README.md:12: 'docs/bench-gone.md' names no file"
                 "README.md:13: link '../outside.md'")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the link check did not report \"${expected}\":\n${out}")
  endif()
endforeach()
foreach(unexpected "guide.md" "a.png'" "example.org" "fenced-away" "nowhere.md")
  string(FIND "${out}" "${unexpected}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the link check reported \"${unexpected}\", which is fine:\n${out}")
  endif()
endforeach()

file(WRITE "${WORK}/repo/README.md" "# Fixture\n\n${good_text}\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${WORK}/repo -P "${CHECKER}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the link check failed a repository whose links all resolve:\n${out}")
endif()
file(REMOVE_RECURSE "${WORK}")
message(STATUS "the link check reports each kind of broken link and passes the good ones")
