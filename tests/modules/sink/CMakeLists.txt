exvis_add_tests(LIBS exvis_modules exvis_formats exvis_shape TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
