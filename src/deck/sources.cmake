neckdyn_area(deck
  SOURCES
    src/deck/reader.cpp
    src/deck/fields.cpp
    src/deck/expression.cpp
    src/deck/diagnostics.cpp
    src/deck/lexer.cpp
    src/deck/directives.cpp
    src/deck/cards.cpp
    src/deck/registry.cpp
    src/deck/keywords_rigid.cpp
    src/deck/keywords_joint.cpp
    src/deck/keywords_contact.cpp
    src/deck/keywords_implicit.cpp
    src/deck/resolve.cpp
  DEPENDS model)
