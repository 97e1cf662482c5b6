//! A small XML reader for the tests of written files, over quick-xml: every element with
//! its attributes and its text, in document order.

#![allow(dead_code)] // each test file uses a different subset

use quick_xml::events::{BytesStart, Event};
use quick_xml::XmlVersion;

/// An element: name, attributes, the text directly inside it, and the index of its
/// parent element.
#[derive(Clone, Debug)]
pub struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub text: String,
    pub parent: Option<usize>,
}

impl Element {
    /// The value of an attribute.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

fn element(e: &BytesStart, parent: Option<usize>) -> Element {
    let attrs = e
        .attributes()
        .map(|a| {
            let a = a.expect("a well-formed attribute");
            let value = a.normalized_value(XmlVersion::Implicit1_0).expect("a valid value");
            (a.key.as_ref().to_string(), value.into_owned())
        })
        .collect();
    Element {
        name: e.name().as_ref().to_string(),
        attrs,
        text: String::new(),
        parent,
    }
}

/// Every element of a document, in the order of their start tags; panics unless the
/// document is well-formed.
pub fn elements(text: &str) -> Vec<Element> {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut out: Vec<Element> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                out.push(element(&e, open.last().copied()));
                open.push(out.len() - 1);
            }
            Event::Empty(e) => out.push(element(&e, open.last().copied())),
            Event::Text(t) => {
                if let Some(&i) = open.last() {
                    out[i].text.push_str(&t.xml10_content());
                }
            }
            Event::End(_) => {
                open.pop().expect("balanced tags");
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(open.is_empty(), "unclosed elements");
    out
}
