exvis_add_tests(LIBS exvis_synthetic)
