neckdyn_area(contact SOURCES src/contact/segments.cpp src/contact/contact_set.cpp DEPENDS model loads elements)
