# A tip reference handed to a joint controller must not compile (issue: typed control
# spaces). Run with -DCXX=... -DFLAGS=... -DSNIPPET=...; fails unless the joint version
# compiles and the tip version fails with an error that names the reference types.
separate_arguments(flag_list UNIX_COMMAND "${FLAGS}")
execute_process(COMMAND ${CXX} ${flag_list} -fsyntax-only ${SNIPPET}
                RESULT_VARIABLE joint_rc ERROR_VARIABLE joint_err)
if(NOT joint_rc EQUAL 0)
  message(FATAL_ERROR "the joint-reference version does not compile:\n${joint_err}")
endif()
execute_process(COMMAND ${CXX} ${flag_list} -DTIP_INTO_JOINT -fsyntax-only ${SNIPPET}
                RESULT_VARIABLE tip_rc ERROR_VARIABLE tip_err)
if(tip_rc EQUAL 0)
  message(FATAL_ERROR "a TipReference was accepted by a joint-space controller's step()")
endif()
if(NOT tip_err MATCHES "TipReference" OR NOT tip_err MATCHES "JointReferenceT")
  message(FATAL_ERROR "the compiler refused, but not for the reference type:\n${tip_err}")
endif()
message(STATUS "a TipReference does not compile into a joint controller: as required")
