exvis_add_tests(LIBS exvis_bundle)
